# The C++ tools among the scripts of tools/ (built into build/tools/).
# What users run (tools/user/): carmen2lcm, installed.
add_executable(carmen2lcm user/carmen2lcm.cpp)
target_link_libraries(carmen2lcm PRIVATE rbpf_io rbpf_lcm)
install(TARGETS carmen2lcm RUNTIME DESTINATION bin)

# A diagnostic for research on the filter (tools/research/), not installed.
add_executable(particle-spread research/particle-spread.cpp)
target_link_libraries(particle-spread PRIVATE rbpf_app_support rbpf_core rbpf_io)
