# The filter and its parts: no I/O, no LCM, no global mutable state.
add_library(rbpf_core STATIC
  slam_config.cpp
  filter/motion_model.cpp
  map/grid_map.cpp
  map/scan_points.cpp
  matching/beam_score.cpp
  matching/beam_score_f32.cpp
  matching/scan_matcher.cpp
  filter/proposal.cpp
  filter/resampler.cpp
  trajectory/trajectory_tree.cpp
  map/occupancy_grid.cpp
  filter/particle_budget.cpp
  filter/memory_account.cpp
  trajectory/trajectory_interpolation.cpp
  filter/particle_filter.cpp
  backend/pose_graph.cpp
  matching/correlative_matcher.cpp
  matching/tracking_guard.cpp
  odometry/odometry_buffer.cpp
  odometry/time_offset_fit.cpp
  odometry/corrected_odometry.cpp
  odometry/scan_pairing.cpp
  odometry/log_time_offset.cpp
  odometry/scan_tracker.cpp
  backend/closure_search.cpp
  backend/closure_graph.cpp
  backend/loop_closer.cpp
  backend/path_refinement.cpp
  slam_pipeline.cpp
  health.cpp
)
target_link_libraries(rbpf_core PUBLIC rbpf_types)
# OpenMP privately: what links rbpf_core links the runtime but compiles
# without -fopenmp (RBPF_OPENMP_COMPILE_OPTIONS in the top CMakeLists).
if(RBPF_OPENMP)
  target_link_libraries(rbpf_core PRIVATE OpenMP::OpenMP_CXX)
else()
  target_compile_options(rbpf_core PRIVATE ${RBPF_OPENMP_COMPILE_OPTIONS})
endif()
# RBPF_SIMD=OFF: the scan matcher's beam search takes the scalar path (beam_score.h).
set_source_files_properties(matching/beam_score.cpp matching/beam_score_f32.cpp PROPERTIES
  COMPILE_DEFINITIONS "RBPF_SIMD=$<BOOL:${RBPF_SIMD}>")
