# End-to-end tests: the whole pipeline on the simulated world, on the benchmark
# logs (skipped when absent), and the command line itself.
rbpf_add_test(sim_mapping_test SOURCES sim_mapping_test.cpp LIBS rbpf_core rbpf_io rbpf_sim ZLIB::ZLIB
              LABELS e2e)
rbpf_add_test(dataset_accuracy_test SOURCES dataset_accuracy_test.cpp LIBS rbpf_core rbpf_io ZLIB::ZLIB
              LABELS dataset)

# cli_test.sh runs the binary itself, so a cross build hands it a wrapper that
# starts it through the toolchain's emulator (qemu-user).
set(cli_binary $<TARGET_FILE:rbpf-slam>)
if(CMAKE_CROSSCOMPILING_EMULATOR)
  list(JOIN CMAKE_CROSSCOMPILING_EMULATOR " " emulator)
  set(cli_binary ${CMAKE_CURRENT_BINARY_DIR}/rbpf-slam-emulated)
  file(GENERATE OUTPUT ${cli_binary}
       CONTENT "#!/bin/sh\nexec ${emulator} $<TARGET_FILE:rbpf-slam> \"$@\"\n"
       FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
                        WORLD_READ WORLD_EXECUTE)
endif()
add_test(NAME cli_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh ${cli_binary})
set_tests_properties(cli_test PROPERTIES LABELS e2e)
