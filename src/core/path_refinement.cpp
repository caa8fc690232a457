#include "core/path_refinement.h"

#include <algorithm>
#include <cmath>

#include "core/parallel_for.h"
#include "core/scan_points.h"

namespace rbpf {

std::vector<Pose2> refine_path_once(const std::vector<const TrajectoryNode*>& path, const GridMap& map,
                                    const SlamConfig& config, int num_threads, RefinementRound* round) {
  const ScanMatcher matcher(scan_matcher_params(config));
  std::vector<Pose2> poses(path.size());
  parallel_for(static_cast<int>(path.size()), num_threads, path.size() > 1, Schedule::kDynamic, [&](int u) {
    const TrajectoryNode& node = *path[static_cast<size_t>(u)];
    poses[static_cast<size_t>(u)] = matcher.match(map, node.pose, make_scan_points(*node.scan, config)).pose;
  });
  if (round != nullptr && !path.empty()) {
    *round = RefinementRound{};
    for (size_t u = 0; u < path.size(); ++u) {
      const double moved = std::hypot(poses[u].x - path[u]->pose.x, poses[u].y - path[u]->pose.y);
      round->mean_move_m += moved;
      round->max_move_m = std::max(round->max_move_m, moved);
      round->mean_turn_rad += std::fabs(normalize_angle(poses[u].theta - path[u]->pose.theta));
    }
    round->mean_move_m /= static_cast<double>(path.size());
    round->mean_turn_rad /= static_cast<double>(path.size());
  }
  return poses;
}

}  // namespace rbpf
