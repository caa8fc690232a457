# Adapters: CARMEN log input, trajectory / relations / map files, the evaluator.
add_library(rbpf_io STATIC
  line_source.cpp
  carmen_parser.cpp
  carmen_reader.cpp
  trajectory_io.cpp
  relations.cpp
  evaluator.cpp
  png_writer.cpp
  map_writer.cpp
  carmen_writer.cpp
)
target_link_libraries(rbpf_io PUBLIC rbpf_types PRIVATE ZLIB::ZLIB)
