// LoopClosureOptions: the loop-closing back-end's parameters
// (core/backend/loop_closer.h), the only copy of their defaults.
#pragma once

#include <cstdint>

namespace rbpf {

struct LoopClosureOptions {
  // At an update, the best particle's earlier nodes at least loop_min_travel_m
  // of travel back whose poses lie within the search window of the current
  // pose (half-width loop_window_base_m + loop_window_per_m x the travel since
  // them, at most loop_max_window_m; the same for the angle) are searched for
  // the scans of the last loop_query_travel_m, with CorrelativeMatcher.
  bool loop_closure = true;
  double loop_min_travel_m = 30.0;
  double loop_window_base_m = 1.0;
  double loop_window_per_m = 0.03;  // the drift a path can gather: 3% of travel
  double loop_max_window_m = 15.0;
  double loop_angle_base_rad = 0.1;
  double loop_angle_per_m = 0.0005;  // ~0.03 deg per metre driven
  double loop_max_angle_rad = 0.35;  // 20 deg
  double loop_query_travel_m = 10.0;  // the query: scans of the last this many metres
  double loop_search_every_m = 5.0;   // travel between two searches
  int loop_max_reference_nodes = 150;  // the nearest candidates make the reference
  double loop_resolution_m = 0.1;      // correlation grid cell and search step
  double loop_blur_m = 0.1;            // sigma of the grid's blur
  double loop_min_score = 0.55;        // CorrelativeMatcher's score in [0, 1]
  double loop_uniqueness_ratio = 0.9;  // a rival within this ratio of the best: ambiguous
  double loop_exclusion_m = 1.0;       // a rival lies more than this from the best
  uint64_t loop_max_evaluations = 60'000'000;  // point lookups per search: its time bound
  double loop_sigma_m = 0.05;    // a closure edge's std, translation
  double loop_sigma_rad = 0.01;  // and rotation
  double loop_max_residual = 3.0;  // after optimising, a closure whose Mahalanobis error exceeds this is dropped
  // The graph's edges between consecutive updates: std of the filter's
  // relative pose, a floor plus a share of the step (its drift).
  double chain_sigma_m = 0.01;
  double chain_sigma_per_m = 0.02;
  double chain_sigma_rad = 0.002;
  double chain_sigma_rad_per_m = 0.002;
  // Below these the filter's own matcher holds the map (its basin is a few
  // cells), and a rebuild from closures at the level of their own error only
  // perturbs it; beyond them the path has drifted out of its reach
  // (docs/design/back-end.md, "Pose graph and pruning").
  double loop_min_correction_m = 0.25;  // the map is rebuilt when the current pose moves more
  double loop_min_correction_rad = 0.05;
  // A correction beyond those is taken when the next search agrees to within:
  double loop_confirm_m = 0.3;
  double loop_confirm_rad = 0.03;
};

}  // namespace rbpf
