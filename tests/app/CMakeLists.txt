# Unit tests of the command's support code: board profiles (board/*.json),
# the filter options of `map` and `live` (slam_options.h, byte_size.h), the
# parameter table as the config readers see it (config_fields.h, and
# docs/design/parameters.md), summary.json's schema (run_summary.h).
rbpf_add_test(app_test SOURCES board_profile_test.cpp slam_options_test.cpp config_fields_test.cpp
              run_summary_test.cpp LIBS rbpf_app_support)
# MappingSession when the filter runs out of memory (tests/core/failing_new.h).
rbpf_add_test(mapping_session_test SOURCES mapping_session_test.cpp LIBS rbpf_app_support ZLIB::ZLIB)
