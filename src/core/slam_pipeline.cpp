#include "core/slam_pipeline.h"

#include "core/trajectory_tree.h"

namespace rbpf {

SlamPipeline::SlamPipeline(const SlamConfig& config)
    : loop_closure_(config.loop_closure), filter_(config), loops_(config) {}

bool SlamPipeline::process(const LaserScan& scan) {
  corrected_ = false;
  if (!filter_.process(scan)) return false;
  if (!loop_closure_ || filter_.particles().empty()) return true;
  const std::vector<const TrajectoryNode*> path = lineage(filter_.particles()[filter_.best_index()].node.get());
  if (const auto poses = loops_.on_update(path)) {
    filter_.rebase(*poses);
    corrected_ = true;
  }
  return true;
}

}  // namespace rbpf
