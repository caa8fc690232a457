# End-to-end tests: the whole pipeline on the simulated world (one
# executable), on the benchmark logs (skipped when absent), and the command
# line itself.
rbpf_add_test(e2e_test SOURCES sim_mapping_test.cpp loop_closure_test.cpp
              LIBS rbpf_core rbpf_io rbpf_sim ZLIB::ZLIB LABELS e2e COST 100)
rbpf_add_test(dataset_accuracy_test SOURCES dataset_accuracy_test.cpp LIBS rbpf_core rbpf_io ZLIB::ZLIB
              LABELS dataset COST 200)

# cli_test.sh runs the binary itself, so a cross build hands it a wrapper that
# starts it through the toolchain's emulator (qemu-user).
# rbpf_program(VAR target): the path that runs `target`, through a wrapper.
function(rbpf_program var target)
  set(path $<TARGET_FILE:${target}>)
  if(CMAKE_CROSSCOMPILING_EMULATOR)
    list(JOIN CMAKE_CROSSCOMPILING_EMULATOR " " emulator)
    set(path ${CMAKE_CURRENT_BINARY_DIR}/${target}-emulated)
    file(GENERATE OUTPUT ${path}
         CONTENT "#!/bin/sh\nexec ${emulator} $<TARGET_FILE:${target}> \"$@\"\n"
         FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
                          WORLD_READ WORLD_EXECUTE)
  endif()
  set(${var} ${path} PARENT_SCOPE)
endfunction()
rbpf_program(cli_binary rbpf-slam)
rbpf_program(carmen2lcm_binary carmen2lcm)
rbpf_program(spread_binary particle-spread)
add_test(NAME cli_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh ${cli_binary})
set_tests_properties(cli_test PROPERTIES LABELS e2e)
add_test(NAME cli_input_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli_input_test.sh ${cli_binary})
set_tests_properties(cli_input_test PROPERTIES LABELS e2e)
add_test(NAME save_every_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/save_every_test.sh ${cli_binary})
set_tests_properties(save_every_test PROPERTIES LABELS e2e)
add_test(NAME service_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/service_test.sh ${cli_binary} ${PROJECT_SOURCE_DIR})
set_tests_properties(service_test PROPERTIES LABELS "e2e;network")
add_test(NAME particle_spread_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/particle_spread_test.sh ${cli_binary} ${spread_binary})
set_tests_properties(particle_spread_test PROPERTIES LABELS e2e)
add_test(NAME loop_errors_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/loop_errors_test.sh ${PROJECT_SOURCE_DIR}/tools/research/loop-errors.py)
set_tests_properties(loop_errors_test PROPERTIES LABELS e2e)
add_test(NAME results_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/results_test.sh ${cli_binary} ${PROJECT_SOURCE_DIR}/tools/docs/results.py)
set_tests_properties(results_test PROPERTIES LABELS e2e)
add_test(NAME results_robustness_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/results_robustness_test.sh ${cli_binary} ${PROJECT_SOURCE_DIR}/tools/docs/results.py)
set_tests_properties(results_robustness_test PROPERTIES LABELS e2e)

# One short simulated case per odometry fault (the full matrix is
# tools/docs/results.py --robustness, hours, not here): each maps one office
# lap with its fault and is held to the fault-free lap's error, which the
# fixture sim_fault_reference measures first.
set(sim_faults_dir ${CMAKE_CURRENT_BINARY_DIR}/sim_faults)
add_test(NAME sim_fault_reference
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sim_faults_test.sh ${cli_binary} ${sim_faults_dir} reference)
set_tests_properties(sim_fault_reference PROPERTIES LABELS e2e FIXTURES_SETUP sim_fault_reference)
foreach(fault latency turn-loss slips heading-bias laser-offset odom-none)
  add_test(NAME sim_fault_${fault}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sim_faults_test.sh ${cli_binary} ${sim_faults_dir} ${fault})
  set_tests_properties(sim_fault_${fault} PROPERTIES LABELS e2e FIXTURES_REQUIRED sim_fault_reference)
endforeach()

# The LCM bridge end to end: publisher -> monitor (tools/user/rbpf-monitor, on the
# host's Python even for a cross build), and an LCM log replayed into `live`.
set(RBPF_PYTHON "${PROJECT_SOURCE_DIR}/.venv/bin/python" CACHE FILEPATH
    "Python with lcm, numpy and matplotlib (tools/setup-venv.sh)")
add_test(NAME lcm_e2e_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/lcm_e2e_test.sh ${cli_binary} ${carmen2lcm_binary}
                 ${RBPF_PYTHON} ${PROJECT_SOURCE_DIR}/tools/user/rbpf-monitor)
set_tests_properties(lcm_e2e_test PROPERTIES LABELS "e2e;network" SKIP_RETURN_CODE 77 TIMEOUT 900)
# The monitor's logic (closures drawn on the latest path, the health in the
# status, bad messages) over LCM's in-process memq://: no network, no window.
add_test(NAME monitor_test
         COMMAND sh -c "[ -x \"$0\" ] || { echo \"SKIP: no $0 (run tools/setup-venv.sh)\"; exit 77; }; exec \"$0\" \"$@\""
                 ${RBPF_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/monitor_test.py ${PROJECT_SOURCE_DIR}/tools/user/rbpf-monitor)
set_tests_properties(monitor_test PROPERTIES LABELS e2e SKIP_RETURN_CODE 77)
add_test(NAME odometry_stream_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/odometry_stream_test.sh ${cli_binary} ${carmen2lcm_binary}
                 ${RBPF_PYTHON})
set_tests_properties(odometry_stream_test PROPERTIES LABELS "e2e;network" SKIP_RETURN_CODE 77 TIMEOUT 900)

# tools/user/bag2carmen (host Python on the rosbags package): bags that rosbags
# itself writes from the simulated office convert and map like the CARMEN log
# (and one through LCM into live); the Intel log as a bag maps like the log.
# A host tool: not run under a cross build's emulator.
if(NOT CMAKE_CROSSCOMPILING)
  add_test(NAME bag_test
           COMMAND sh -c "[ -x \"$0\" ] || { echo \"SKIP: no $0 (run tools/setup-venv.sh)\"; exit 77; }; exec \"$0\" \"$@\""
                   ${RBPF_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/bag_test.py ${cli_binary}
                   ${PROJECT_SOURCE_DIR}/tools/user/bag2carmen)
  set_tests_properties(bag_test PROPERTIES LABELS "e2e;network" SKIP_RETURN_CODE 77 TIMEOUT 900)
  add_test(NAME bag_dataset_test
           COMMAND sh -c "[ -x \"$0\" ] || { echo \"SKIP: no $0 (run tools/setup-venv.sh)\"; exit 77; }; exec \"$0\" \"$@\""
                   ${RBPF_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/bag_dataset_test.py ${cli_binary}
                   ${PROJECT_SOURCE_DIR}/tools/user/bag2carmen ${PROJECT_SOURCE_DIR})
  set_tests_properties(bag_dataset_test PROPERTIES LABELS "e2e;dataset" SKIP_RETURN_CODE 77 TIMEOUT 900 COST 200)
endif()
