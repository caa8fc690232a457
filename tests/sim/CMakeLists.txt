# Simulator: floor plans and ray casting, the simulated log and its files.
rbpf_add_test(world_test SOURCES world_test.cpp LIBS rbpf_sim)
rbpf_add_test(simulator_test SOURCES simulator_test.cpp LIBS rbpf_sim)
rbpf_add_test(simulator_faults_test SOURCES simulator_faults_test.cpp LIBS rbpf_sim)
