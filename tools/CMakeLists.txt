# C++ tools beside the scripts of tools/.
add_executable(carmen2lcm carmen2lcm.cpp)
target_link_libraries(carmen2lcm PRIVATE rbpf_io rbpf_lcm)
install(TARGETS carmen2lcm RUNTIME DESTINATION bin)

# A diagnostic for research on the filter, not installed.
add_executable(particle-spread particle-spread.cpp)
target_link_libraries(particle-spread PRIVATE rbpf_app_support rbpf_core rbpf_io)
