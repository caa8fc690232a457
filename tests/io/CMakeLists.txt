# Unit tests of the io adapters (CARMEN input, trajectory/relations files,
# evaluator, map writers), one executable. The evaluator test also checks the
# odometry-only baseline on the benchmark datasets when they are present
# (skipped otherwise). io_test_util.h writes gzip files, hence ZLIB::ZLIB.
rbpf_add_test(io_test LIBS rbpf_io ZLIB::ZLIB SOURCES
  line_source_test.cpp
  carmen_parser_test.cpp
  carmen_reader_test.cpp
  trajectory_io_test.cpp
  evaluator_test.cpp
  map_writer_test.cpp
)
