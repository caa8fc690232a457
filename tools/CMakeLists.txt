# C++ tools beside the scripts of tools/.
add_executable(carmen2lcm carmen2lcm.cpp)
target_link_libraries(carmen2lcm PRIVATE rbpf_io rbpf_lcm)
install(TARGETS carmen2lcm RUNTIME DESTINATION bin)
