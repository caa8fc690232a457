// LoopCloser: the back-end beside the particle filter. It finds where the
// best particle's path comes back to a place it mapped long ago, adds that as
// a constraint, and optimises the path as a pose graph; the filter then goes
// on from the corrected path (ParticleFilter::rebase, driven by SlamPipeline).
//
// Why: in long corridors the particle set collapses to one lineage and the
// filter's matcher only pulls a pose in from about ±0.1 m, so a robot that
// comes back to a loop metres off draws the corridor twice
// (docs/LOOP-CLOSURE.md). Graph-based systems close such loops explicitly
// (Hess et al. 2016; Karto); this is that step for a particle filter.
//
// At an update, when the robot has driven loop_search_every_m since the last
// search:
//   candidates  nodes of the path at least loop_min_travel_m of travel back
//               whose pose lies within the window of the current pose; the
//               window grows with the travel since the node (the drift that
//               can have built up), up to loop_max_window_m / loop_max_angle_rad;
//   reference   the scans of the loop_max_reference_nodes nearest candidates,
//               in the world, as a CorrelationGrid;
//   query       the scans of the last loop_query_travel_m (one scan in a
//               corridor constrains little), in the current node's frame;
//   search      CorrelativeMatcher over the widest candidate window; accepted
//               only when it scores >= loop_min_score and no pose more than
//               loop_exclusion_m away scores within loop_uniqueness_ratio of it;
//   graph       the path's update poses, edges between consecutive updates
//               (the filter's relative poses, std chain_sigma_* growing with
//               the step) and every accepted closure (std loop_sigma_*, Huber
//               kernel), optimised by PoseGraph; a closure whose error after
//               optimising is over loop_max_residual σ is dropped as
//               inconsistent with the others.
//   confirmation a closure that would move the current pose by more than
//               loop_min_correction_* (beyond the filter's own reach) is
//               taken only when the next search finds the same correction
//               (within loop_confirm_m / loop_confirm_rad); then both are.
//   at the end  the graph optimised once more, taken when it moves any node
//               beyond loop_min_correction_* (final_correction).
// The work of one search is bounded by loop_max_evaluations point lookups
// and loop_max_reference_nodes.
//
// Deterministic: serial, from the path alone.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "core/common/pose.h"
#include "core/backend/pose_graph.h"
#include "core/matching/scan_matcher.h"
#include "core/slam_config.h"
#include "core/trajectory/trajectory_tree.h"

namespace rbpf {

// One closure found by a search, accepted or not.
struct LoopClosure {
  int update = 0;          // the current node
  int anchor_update = 0;   // the earlier node the constraint is tied to
  Pose2 measured;          // between(anchor pose, current pose) as matched
  double score = 0.0;
  double second_score = 0.0;  // the best rival's score (0 when none came within the ratio)
  bool accepted = false;
  Pose2 pose_before;       // the current node's pose before and after optimising
  Pose2 pose_after;
};

struct LoopStats {
  size_t searches = 0;        // searches run (candidates were in a window)
  size_t found = 0;           // a pose scored >= loop_min_score
  size_t accepted = 0;
  size_t rejected_ambiguous = 0;     // a rival within the uniqueness ratio
  size_t rejected_inconsistent = 0;  // dropped after optimising (residual over the bound)
  size_t rejected_unconfirmed = 0;   // a large correction the next search did not repeat
  size_t capped = 0;                 // stopped at loop_max_evaluations: nothing taken
  size_t optimisations = 0;
  size_t corrections = 0;            // optimisations that moved the current pose enough to rebase
  bool final_correction = false;     // final_correction() returned poses
  double search_s = 0.0;
  double max_search_s = 0.0;
  double optimise_s = 0.0;
  double max_optimise_s = 0.0;
};

class LoopCloser {
 public:
  // `config` must be valid (SlamConfig::validate()).
  explicit LoopCloser(const SlamConfig& config);

  // After a filter update, with the best particle's path (lineage(): root
  // first, path[u] the node of update u). Returns the optimised pose of every
  // node of `path` when a closure was accepted and moved the current pose by
  // more than loop_min_correction_*; nothing otherwise.
  std::optional<std::vector<Pose2>> on_update(const std::vector<const TrajectoryNode*>& path);

  // At the end of the run, with the best path as on_update takes it: the
  // graph of every accepted closure optimised once more. Returns its poses
  // when they move any node (not only the current one, which is all that
  // on_update looks at) by more than loop_min_correction_*; nothing
  // otherwise. Why: a closure that corrects the current node by centimetres
  // can still straighten the middle of the loop it closes by decimetres
  // (ACES seed 4: 0.375 m; docs/LOOP-CLOSURE.md, section 8).
  std::optional<std::vector<Pose2>> final_correction(const std::vector<const TrajectoryNode*>& path);

  const LoopStats& stats() const { return stats_; }
  // Every closure a search found, in order (accepted or rejected).
  const std::vector<LoopClosure>& closures() const { return closures_; }
  // Closures found since the last call (for publishing), then cleared.
  std::vector<LoopClosure> take_new_closures();
  // Bytes held between updates (the accepted edges and the closure log).
  size_t memory_bytes() const;

 private:
  struct Found {
    int anchor = 0;
    Pose2 measured;
    double score = 0.0, second = 0.0;
    bool unique = false;
  };
  std::optional<Found> search(const std::vector<const TrajectoryNode*>& path,
                              const std::vector<double>& travel);
  // `found` climbed to the sub-cell optimum of the query on the reference.
  Pose2 refine(const std::vector<Eigen::Vector2d>& reference, const std::vector<Eigen::Vector2d>& query,
               const Pose2& found) const;
  // Optimises the graph of `path` with every accepted edge; returns the poses
  // or nothing when the newest edge was dropped as inconsistent.
  std::optional<std::vector<Pose2>> optimise(const std::vector<const TrajectoryNode*>& path);
  // optimise(), its time counted in stats_ (once per call: optimise recurses).
  std::optional<std::vector<Pose2>> timed_optimise(const std::vector<const TrajectoryNode*>& path);

  // A closure whose correction is beyond loop_min_correction_*, waiting for
  // the next search to agree (loop_confirm_*).
  struct Pending {
    PoseGraphEdge edge;
    Pose2 correction;  // world frame: matched pose ⊕ current pose⁻¹
    LoopClosure closure;
  };

  SlamConfig config_;
  ScanMatcher matcher_;
  std::optional<Pending> pending_;
  std::vector<PoseGraphEdge> loop_edges_;  // accepted closures, node indices = update numbers
  std::vector<LoopClosure> closures_;
  size_t published_ = 0;
  double last_search_travel_m_ = 0.0;
  LoopStats stats_;
};

}  // namespace rbpf
