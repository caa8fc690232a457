# Unit tests of the filter core: one executable per unit, each built from tiny
# hand-made inputs whose expected answers are worked out in the comments.
rbpf_add_test(pose_test SOURCES pose_test.cpp LIBS rbpf_core)
rbpf_add_test(random_stream_test SOURCES random_stream_test.cpp LIBS rbpf_core)
rbpf_add_test(motion_model_test SOURCES motion_model_test.cpp LIBS rbpf_core)
rbpf_add_test(grid_map_test SOURCES grid_map_test.cpp LIBS rbpf_core)
rbpf_add_test(scan_points_test SOURCES scan_points_test.cpp LIBS rbpf_core)
rbpf_add_test(scan_matcher_test SOURCES scan_matcher_test.cpp LIBS rbpf_core)
rbpf_add_test(resampler_test SOURCES resampler_test.cpp LIBS rbpf_core)
rbpf_add_test(trajectory_tree_test SOURCES trajectory_tree_test.cpp LIBS rbpf_core)
rbpf_add_test(occupancy_grid_test SOURCES occupancy_grid_test.cpp LIBS rbpf_core)
rbpf_add_test(slam_config_test SOURCES slam_config_test.cpp LIBS rbpf_core)
rbpf_add_test(particle_filter_test SOURCES particle_filter_test.cpp LIBS rbpf_core)
rbpf_add_test(particle_budget_test SOURCES particle_budget_test.cpp LIBS rbpf_core)
