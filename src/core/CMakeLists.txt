# The filter and its parts: no I/O, no LCM, no global mutable state.
add_library(rbpf_core STATIC
  slam_config.cpp
  motion_model.cpp
  grid_map.cpp
  scan_points.cpp
  scan_matcher.cpp
  proposal.cpp
  resampler.cpp
  trajectory_tree.cpp
  occupancy_grid.cpp
  particle_budget.cpp
  particle_filter.cpp
)
target_link_libraries(rbpf_core PUBLIC rbpf_types)
if(RBPF_OPENMP)
  target_link_libraries(rbpf_core PUBLIC OpenMP::OpenMP_CXX)
endif()
