#include "core/backend/closure_graph.h"

#include <cmath>
#include <utility>

#include <Eigen/Core>

namespace rbpf {
namespace {

Eigen::Matrix3d information(double sigma_m, double sigma_rad) {
  return Eigen::Vector3d(1.0 / (sigma_m * sigma_m), 1.0 / (sigma_m * sigma_m),
                         1.0 / (sigma_rad * sigma_rad))
      .asDiagonal();
}

}  // namespace

ClosureGraph::ClosureGraph(const LoopClosureOptions& config) : config_(config) {}

PoseGraphEdge ClosureGraph::closure_edge(int from, int to, const Pose2& measured) const {
  PoseGraphEdge edge;
  edge.from = from;
  edge.to = to;
  edge.measurement = measured;
  edge.information = information(config_.loop_sigma_m, config_.loop_sigma_rad);
  edge.robust = true;
  return edge;
}

ClosureGraph::Result ClosureGraph::optimise(const std::vector<const TrajectoryNode*>& path) {
  Result result;
  for (;;) {
    ++result.optimisations;
    PoseGraph graph;
    for (const TrajectoryNode* n : path) graph.add_node(n->pose);
    for (size_t u = 1; u < path.size(); ++u) {
      PoseGraphEdge e;
      e.from = static_cast<int>(u - 1);
      e.to = static_cast<int>(u);
      e.measurement = between(path[u - 1]->pose, path[u]->pose);
      const double step = std::hypot(e.measurement.x, e.measurement.y);
      e.information = information(config_.chain_sigma_m + config_.chain_sigma_per_m * step,
                                  config_.chain_sigma_rad + config_.chain_sigma_rad_per_m * step);
      graph.add_edge(e);
    }
    const int first_closure = static_cast<int>(graph.edge_count());
    for (const PoseGraphEdge& e : closures_) graph.add_edge(e);
    graph.optimise();
    const double bound = config_.loop_max_residual * config_.loop_max_residual;
    std::vector<PoseGraphEdge> kept;
    bool newest_kept = true;
    for (size_t i = 0; i < closures_.size(); ++i) {
      if (graph.edge_chi2(first_closure + static_cast<int>(i)) <= bound)
        kept.push_back(closures_[i]);
      else if (i + 1 == closures_.size())
        newest_kept = false;
    }
    if (kept.size() == closures_.size()) {
      result.poses = graph.poses();
      return result;
    }
    result.dropped_older += closures_.size() - kept.size() - (newest_kept ? 0 : 1);
    closures_ = std::move(kept);
    if (!newest_kept) return result;
  }
}

}  // namespace rbpf
