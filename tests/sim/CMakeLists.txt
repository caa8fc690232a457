# Simulator: floor plans and ray casting, the simulated log and its files.
rbpf_add_test(sim_test SOURCES world_test.cpp simulator_test.cpp simulator_faults_test.cpp LIBS rbpf_sim COST 50)
