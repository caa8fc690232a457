# Unit tests of the filter core, each built from tiny hand-made inputs whose
# expected answers are worked out in the comments: one executable for the
# folder, and one for each unit that replaces the global operator new
# (failing_new.h, to be included by one source file of an executable).
# The folders mirror src/core; the helpers the folders share (room_world.h,
# failing_new.h) sit here.
include_directories(${CMAKE_CURRENT_SOURCE_DIR})
rbpf_add_test(core_test LIBS rbpf_core SOURCES
  common/pose_test.cpp
  common/random_stream_test.cpp
  common/parallel_for_test.cpp
  common/stopwatch_test.cpp
  filter/motion_model_test.cpp
  filter/resampler_test.cpp
  filter/proposal_test.cpp
  filter/particle_filter_test.cpp
  filter/particle_budget_test.cpp
  filter/filter_limits_test.cpp
  map/grid_map_test.cpp
  map/scan_points_test.cpp
  map/occupancy_grid_test.cpp
  matching/scan_matcher_test.cpp
  matching/beam_score_test.cpp
  matching/beam_score_f32_test.cpp
  matching/correlative_matcher_test.cpp
  matching/tracking_guard_test.cpp
  trajectory/trajectory_tree_test.cpp
  trajectory/trajectory_interpolation_test.cpp
  backend/pose_graph_test.cpp
  backend/path_refinement_test.cpp
  backend/closure_search_test.cpp
  backend/closure_graph_test.cpp
  backend/loop_closer_test.cpp
  odometry/odometry_buffer_test.cpp
  odometry/time_offset_fit_test.cpp
  odometry/corrected_odometry_test.cpp
  odometry/scan_pairing_test.cpp
  odometry/log_time_offset_test.cpp
  odometry/scan_tracker_test.cpp
  slam_config_test.cpp
  slam_pipeline_test.cpp
  health_test.cpp
)
set_source_files_properties(common/parallel_for_test.cpp PROPERTIES COMPILE_OPTIONS "${RBPF_OPENMP_COMPILE_OPTIONS}")
set_source_files_properties(matching/beam_score_test.cpp matching/beam_score_f32_test.cpp PROPERTIES
  COMPILE_DEFINITIONS "RBPF_SIMD=$<BOOL:${RBPF_SIMD}>")
rbpf_add_test(filter_out_of_memory_test COST 50 SOURCES filter/filter_out_of_memory_test.cpp LIBS rbpf_core)
rbpf_add_test(refinement_out_of_memory_test COST 50 SOURCES backend/refinement_out_of_memory_test.cpp LIBS rbpf_core)
