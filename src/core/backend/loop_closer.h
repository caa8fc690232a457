// LoopCloser: the back-end beside the particle filter. It finds where the
// best particle's path comes back to a place it mapped long ago, adds that as
// a constraint, and optimises the path as a pose graph; the filter then goes
// on from the corrected path (ParticleFilter::rebase, driven by SlamPipeline).
// The design: docs/design/back-end.md, "The loop-closing back-end".
//
// Why: in long corridors the particle set collapses to one lineage and the
// filter's matcher only pulls a pose in from about ±0.1 m, so a robot that
// comes back to a loop metres off draws the corridor twice. Graph-based
// systems close such loops explicitly (Hess et al. 2016; Karto); this is that
// step for a particle filter.
//
// LoopCloser keeps the bookkeeping; its parts do the work:
//   when        a search (ClosureSearch) runs at an update when the robot has
//               driven loop_search_every_m since the last search that had
//               candidates;
//   taken       a unique match (ClosureOutcome::kFound) becomes a closure
//               edge of the graph (ClosureGraph), which is optimised and
//               pruned of closures over loop_max_residual; a closure whose
//               own edge is pruned is rejected as inconsistent;
//   confirmation a closure that would move the current pose by more than
//               loop_min_correction_* (beyond the filter's own reach) is
//               held until the next unique match: taken, with the new one,
//               when that match makes the same correction of the world
//               (within loop_confirm_m / loop_confirm_rad), dropped otherwise;
//   correction  the optimised poses are returned (the map rebuilt) only when
//               they move the current pose beyond loop_min_correction_*;
//   at the end  the graph optimised once more, taken when it moves any node
//               beyond loop_min_correction_* (final_correction).
//
// Deterministic: serial, from the path alone.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "core/backend/closure_graph.h"
#include "core/backend/closure_search.h"
#include "core/backend/pose_graph.h"
#include "core/common/pose.h"
#include "core/backend/loop_closure_options.h"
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
  size_t added_to_graph = 0;  // taken into the pose graph; those pruned later count in rejected_inconsistent too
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
  LoopCloser(const LoopClosureOptions& config, const SensorOptions& sensor, const MapOptions& map,
             const ScanMatcherOptions& matcher);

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
  // can still straighten the middle of the loop it closes by decimetres.
  std::optional<std::vector<Pose2>> final_correction(const std::vector<const TrajectoryNode*>& path);

  const LoopStats& stats() const { return stats_; }
  // Every closure a search found, in order (accepted or rejected).
  const std::vector<LoopClosure>& closures() const { return closures_; }
  // Closures found since the last call (for publishing), then cleared.
  std::vector<LoopClosure> take_new_closures();
  // Bytes held between updates (the accepted edges and the closure log).
  size_t memory_bytes() const;

 private:
  // ClosureGraph::optimise, its time and runs counted in stats_.
  ClosureGraph::Result optimise(const std::vector<const TrajectoryNode*>& path);

  // A closure whose correction is beyond loop_min_correction_*, waiting for
  // the next search to agree (loop_confirm_*).
  struct Pending {
    PoseGraphEdge edge;
    Pose2 correction;  // world frame: matched pose ⊕ current pose⁻¹
    LoopClosure closure;
  };

  LoopClosureOptions config_;
  ClosureSearch search_;
  ClosureGraph graph_;  // accepted closures, node indices = update numbers
  std::optional<Pending> pending_;
  std::vector<LoopClosure> closures_;
  size_t published_ = 0;
  double last_search_travel_m_ = 0.0;
  LoopStats stats_;
};

}  // namespace rbpf
