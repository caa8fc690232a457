# Adapters: CARMEN log input, trajectory / relations / map files, the evaluator.
add_library(rbpf_io STATIC
  log/line_source.cpp
  log/carmen_parser.cpp
  log/carmen_reader.cpp
  trajectory_io.cpp
  eval/relations.cpp
  eval/evaluator.cpp
  png_writer.cpp
  map_writer.cpp
  log/carmen_writer.cpp
)
target_link_libraries(rbpf_io PUBLIC rbpf_types PRIVATE ZLIB::ZLIB)
