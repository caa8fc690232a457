# The built-in simulator: floor plans, a driven robot, noisy odometry and laser.
add_library(rbpf_sim STATIC
  world.cpp
  robot.cpp
  simulator.cpp
)
target_link_libraries(rbpf_sim PUBLIC rbpf_types rbpf_io)
