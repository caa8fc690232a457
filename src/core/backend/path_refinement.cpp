#include "core/backend/path_refinement.h"

#include <algorithm>
#include <cmath>

#include "core/map/grid_map.h"
#include "core/common/parallel_for.h"
#include "core/matching/scan_matcher.h"
#include "core/map/scan_points.h"

namespace rbpf {

namespace {

constexpr size_t kFolds = 2;

RefinementRound moves(const std::vector<const TrajectoryNode*>& path, const std::vector<Pose2>& poses) {
  RefinementRound round;
  for (size_t u = 0; u < path.size(); ++u) {
    const double moved = std::hypot(poses[u].x - path[u]->pose.x, poses[u].y - path[u]->pose.y);
    round.mean_move_m += moved;
    round.max_move_m = std::max(round.max_move_m, moved);
    round.mean_turn_rad += std::fabs(normalize_angle(poses[u].theta - path[u]->pose.theta));
  }
  round.mean_move_m /= static_cast<double>(path.size());
  round.mean_turn_rad /= static_cast<double>(path.size());
  return round;
}

}  // namespace

std::vector<Pose2> refine_path_once(const std::vector<const TrajectoryNode*>& path, const SensorOptions& sensor,
                                    const MapOptions& map, const ScanMatcherOptions& matcher_options,
                                    int num_threads, RefinementRound* round, MemoryCounter* tiles,
                                    MemoryCounter* blocks) {
  const ScanMatcher matcher(matcher_options);
  std::vector<Pose2> poses(path.size());
  for (size_t fold = 0; fold < kFolds; ++fold) {
    GridMap others(map.delta_m, tiles, blocks);
    for (size_t u = 0; u < path.size(); ++u)
      if (u % kFolds != fold) add_hits(make_scan_points(*path[u]->scan, sensor, map), path[u]->pose, &others);
    const int in_fold = static_cast<int>((path.size() + kFolds - 1 - fold) / kFolds);
    parallel_for(in_fold, num_threads, in_fold > 1, Schedule::kDynamic, [&](int i) {
      const size_t u = fold + kFolds * static_cast<size_t>(i);
      poses[u] = matcher.match(others, path[u]->pose, make_scan_points(*path[u]->scan, sensor, map)).pose;
    });
  }
  if (round != nullptr && !path.empty()) *round = moves(path, poses);
  return poses;
}

}  // namespace rbpf
