# The `rbpf-slam` command: map, live, eval, simulate.
add_library(rbpf_app_support STATIC
  options/board_profile.cpp
  options/byte_size.cpp
  options/config_fields.cpp
  progress.cpp
  resource_usage.cpp
  options/slam_options.cpp
  mapping_session.cpp
  run_summary.cpp
)
target_include_directories(rbpf_app_support PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(rbpf_app_support PUBLIC rbpf_core rbpf_io rbpf_lcm nlohmann_json::nlohmann_json)
if(TARGET CLI11::CLI11)
  target_link_libraries(rbpf_app_support PUBLIC CLI11::CLI11)
endif()
# The last place `--board NAME` looks for board/NAME.json: this source tree,
# for a binary run from its build directory (see find_board_dir()).
set_source_files_properties(options/board_profile.cpp PROPERTIES
  COMPILE_DEFINITIONS RBPF_SOURCE_BOARD_DIR="${PROJECT_SOURCE_DIR}/board")

add_executable(rbpf-slam
  commands/main.cpp
  commands/cmd_map.cpp
  commands/cmd_eval.cpp
  commands/cmd_simulate.cpp
  commands/cmd_live.cpp
)
target_link_libraries(rbpf-slam PRIVATE rbpf_app_support rbpf_core rbpf_io rbpf_sim)
if(TARGET CLI11::CLI11)
  target_link_libraries(rbpf-slam PRIVATE CLI11::CLI11)
endif()
install(TARGETS rbpf-slam RUNTIME DESTINATION bin)
