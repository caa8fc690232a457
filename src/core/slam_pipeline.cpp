#include "core/slam_pipeline.h"

#include <algorithm>
#include <chrono>

#include "core/trajectory_tree.h"

namespace rbpf {

SlamPipeline::SlamPipeline(const SlamConfig& config)
    : loop_closure_(config.loop_closure), filter_(config), loops_(config) {}

bool SlamPipeline::process(const LaserScan& scan) {
  corrected_ = false;
  const auto t0 = std::chrono::steady_clock::now();
  if (!filter_.process(scan)) return false;
  if (loop_closure_ && !filter_.particles().empty()) {
    const std::vector<const TrajectoryNode*> path = lineage(filter_.particles()[filter_.best_index()].node.get());
    if (const auto poses = loops_.on_update(path)) {
      filter_.rebase(*poses);
      corrected_ = true;
    }
    filter_.set_back_end_bytes(loops_.memory_bytes());
  }
  max_update_s_ = std::max(max_update_s_, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  return true;
}

}  // namespace rbpf
