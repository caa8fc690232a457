# End-to-end tests: the whole pipeline on the simulated world, on the benchmark
# logs (skipped when absent), and the command line itself.
rbpf_add_test(sim_mapping_test SOURCES sim_mapping_test.cpp LIBS rbpf_core rbpf_io rbpf_sim ZLIB::ZLIB
              LABELS e2e)
rbpf_add_test(dataset_accuracy_test SOURCES dataset_accuracy_test.cpp LIBS rbpf_core rbpf_io ZLIB::ZLIB
              LABELS dataset)

add_test(NAME cli_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:rbpf-slam>)
set_tests_properties(cli_test PROPERTIES LABELS e2e)
