#include "core/slam_pipeline.h"

#include <algorithm>

#include "core/common/stopwatch.h"
#include "core/trajectory/trajectory_tree.h"

namespace rbpf {

SlamPipeline::SlamPipeline(const SlamConfig& config)
    : config_(config), filter_(config), tracker_(config, config), loops_(config, config, config, config) {}

bool SlamPipeline::process(const LaserScan& scan) {
  corrected_ = false;
  const Stopwatch watch;
  bool updated = false;
  if (config_.scan_tracker) {
    LaserScan tracked = scan;
    const bool has_map = !filter_.particles().empty();
    const size_t best = has_map ? filter_.best_index() : 0;
    tracked.odometry = tracker_.track(scan, has_map ? &filter_.particles()[best].map : nullptr,
                                      has_map ? filter_.current_pose(best) : Pose2{});
    updated = filter_.process(tracked);
  } else {
    updated = filter_.process(scan);
  }
  if (!updated) return false;
  if (config_.loop_closure && !filter_.particles().empty()) {
    const std::vector<const TrajectoryNode*> path = filter_.best_path();
    if (const auto poses = loops_.on_update(path)) {
      filter_.rebase(*poses);
      corrected_ = true;
    }
    filter_.set_back_end_bytes(loops_.memory_bytes());
  }
  max_update_s_ = std::max(max_update_s_, watch.seconds());
  return true;
}

void SlamPipeline::finish() {
  if (finished_) return;
  finished_ = true;
  if (config_.loop_closure && !filter_.failed() && !filter_.particles().empty()) {
    const std::vector<const TrajectoryNode*> path = filter_.best_path();
    if (const auto poses = loops_.final_correction(path)) filter_.rebase(*poses);
  }
  for (int r = 0; r < config_.refine_rounds; ++r) {
    if (filter_.failed() || filter_.particles().empty()) return;
    const std::vector<const TrajectoryNode*> path = filter_.best_path();
    if (path.size() < 2) return;
    RefinementRound round;
    Stopwatch watch;
    const MemoryAccount& memory = filter_.memory_account();  // the folds' maps are counted as the filter's
    const std::vector<Pose2> poses =
        refine_path_once(path, config_, config_, config_, filter_.threads(), &round, memory.tiles(), memory.blocks());
    const double match_s = watch.lap();
    filter_.rebase(poses);
    refinement_.match_s += match_s;
    refinement_.rebuild_s += watch.seconds();
    refinement_.rounds.push_back(round);
  }
}

}  // namespace rbpf
