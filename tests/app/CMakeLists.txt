# Unit tests of the command's support code: board profiles (board/*.json).
rbpf_add_test(board_profile_test SOURCES board_profile_test.cpp LIBS rbpf_app_support)
