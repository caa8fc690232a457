# Unit tests of the command's support code: board profiles (board/*.json).
rbpf_add_test(board_profile_test SOURCES board_profile_test.cpp LIBS rbpf_app_support)
# The filter options of `map` and `live` (slam_options.h, byte_size.h).
rbpf_add_test(slam_options_test SOURCES slam_options_test.cpp LIBS rbpf_app_support)
# MappingSession when the filter runs out of memory (tests/core/failing_new.h).
rbpf_add_test(mapping_session_test SOURCES mapping_session_test.cpp LIBS rbpf_app_support ZLIB::ZLIB)
# The parameter table: names, ranges, JSON, the preset and docs/design/parameters.md.
rbpf_add_test(config_fields_test SOURCES config_fields_test.cpp LIBS rbpf_app_support)
# summary.json's schema (run_summary.h) on hand-made runs.
rbpf_add_test(run_summary_test SOURCES run_summary_test.cpp LIBS rbpf_app_support)
