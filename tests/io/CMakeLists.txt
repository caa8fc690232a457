# Unit tests of the io adapters (CARMEN input, trajectory/relations files,
# evaluator, map writers). The evaluator test also checks the odometry-only
# baseline on the benchmark datasets when they are present (skipped otherwise).
# io_test_util.h writes gzip files, hence ZLIB::ZLIB for the tests using it.
rbpf_add_test(line_source_test SOURCES line_source_test.cpp LIBS rbpf_io ZLIB::ZLIB)
rbpf_add_test(carmen_parser_test SOURCES carmen_parser_test.cpp LIBS rbpf_io)
rbpf_add_test(carmen_reader_test SOURCES carmen_reader_test.cpp LIBS rbpf_io ZLIB::ZLIB)
rbpf_add_test(trajectory_io_test SOURCES trajectory_io_test.cpp LIBS rbpf_io ZLIB::ZLIB)
rbpf_add_test(evaluator_test SOURCES evaluator_test.cpp LIBS rbpf_io ZLIB::ZLIB)
rbpf_add_test(map_writer_test SOURCES map_writer_test.cpp LIBS rbpf_io ZLIB::ZLIB)
