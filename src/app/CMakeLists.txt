# The `rbpf-slam` command: map, eval, simulate.
add_library(rbpf_app_support STATIC
  byte_size.cpp
  config_fields.cpp
  progress.cpp
  resource_usage.cpp
)
target_include_directories(rbpf_app_support PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(rbpf_app_support PUBLIC rbpf_core nlohmann_json::nlohmann_json)

add_executable(rbpf-slam
  main.cpp
  cmd_map.cpp
  cmd_eval.cpp
  cmd_simulate.cpp
)
target_link_libraries(rbpf-slam PRIVATE rbpf_app_support rbpf_core rbpf_io rbpf_sim)
if(TARGET CLI11::CLI11)
  target_link_libraries(rbpf-slam PRIVATE CLI11::CLI11)
endif()
install(TARGETS rbpf-slam RUNTIME DESTINATION bin)
