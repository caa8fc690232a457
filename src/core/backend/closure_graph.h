// ClosureGraph: the accepted loop closures and the pose graph they make with
// the path (docs/design/back-end.md, "The loop-closing back-end").
//
// The graph of a path: one node per update pose (node u = path[u], node 0
// fixed), an edge between consecutive updates measuring the filter's
// relative pose with std chain_sigma_m + chain_sigma_per_m x step (the angle
// alike, chain_sigma_rad*), and every closure held, with std loop_sigma_* and
// the Huber kernel, optimised by PoseGraph.
//
// Pruning: after optimising, a closure whose Mahalanobis error is over
// loop_max_residual is inconsistent with the others and is dropped for good;
// the graph is then optimised again without it, until every closure held
// fits. Dropping the newest closure ends the optimisation with no poses.
//
// Deterministic: serial, from the path and the closures alone.
#pragma once

#include <cstddef>
#include <optional>
#include <vector>

#include "core/backend/pose_graph.h"
#include "core/common/pose.h"
#include "core/backend/loop_closure_options.h"
#include "core/trajectory/trajectory_tree.h"

namespace rbpf {

class ClosureGraph {
 public:
  // `config` must be valid (SlamConfig::validate()).
  explicit ClosureGraph(const LoopClosureOptions& config);

  // The edge of a closure: node `to` seen from node `from` as `measured`.
  PoseGraphEdge closure_edge(int from, int to, const Pose2& measured) const;
  // Holds `edge` (node indices = indices in the path optimise() is given).
  void add(const PoseGraphEdge& edge) { closures_.push_back(edge); }

  struct Result {
    // The optimised pose of every node of the path; nothing when the newest
    // closure was dropped.
    std::optional<std::vector<Pose2>> poses;
    size_t optimisations = 0;   // PoseGraph runs: one plus one per pruning
    size_t dropped_older = 0;   // closures dropped other than the newest
  };
  // The graph of `path` (root first, not empty) with every closure held,
  // optimised and pruned. Every closure's nodes must lie in `path`.
  Result optimise(const std::vector<const TrajectoryNode*>& path);

  bool empty() const { return closures_.empty(); }
  // The closures held, in the order added (pruned ones gone).
  const std::vector<PoseGraphEdge>& closures() const { return closures_; }
  size_t memory_bytes() const { return closures_.capacity() * sizeof(PoseGraphEdge); }

 private:
  LoopClosureOptions config_;
  std::vector<PoseGraphEdge> closures_;
};

}  // namespace rbpf
