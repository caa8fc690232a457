# The filter and its parts: no I/O, no LCM, no global mutable state.
add_library(rbpf_core STATIC
  slam_config.cpp
  motion_model.cpp
  grid_map.cpp
  scan_points.cpp
  beam_score.cpp
  beam_score_f32.cpp
  scan_matcher.cpp
  proposal.cpp
  resampler.cpp
  trajectory_tree.cpp
  occupancy_grid.cpp
  particle_budget.cpp
  memory_account.cpp
  trajectory_interpolation.cpp
  particle_filter.cpp
  pose_graph.cpp
  correlative_matcher.cpp
  tracking_guard.cpp
  odometry_buffer.cpp
  time_offset_fit.cpp
  corrected_odometry.cpp
  loop_closer.cpp
  path_refinement.cpp
  slam_pipeline.cpp
)
target_link_libraries(rbpf_core PUBLIC rbpf_types)
if(RBPF_OPENMP)
  target_link_libraries(rbpf_core PUBLIC OpenMP::OpenMP_CXX)
endif()
# RBPF_SIMD=OFF: the scan matcher's beam search takes the scalar path (beam_score.h).
set_source_files_properties(beam_score.cpp beam_score_f32.cpp PROPERTIES
  COMPILE_DEFINITIONS "RBPF_SIMD=$<BOOL:${RBPF_SIMD}>")
