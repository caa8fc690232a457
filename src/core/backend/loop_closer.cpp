#include "core/backend/loop_closer.h"

#include <algorithm>
#include <cmath>

#include "core/common/stopwatch.h"

namespace rbpf {
namespace {

// Whether `moved` (a pose's change) is beyond the filter's own reach: the
// rule for rebuilding the map and for asking a closure to be confirmed.
bool beyond_filter_reach(const Pose2& moved, const LoopClosureOptions& c) {
  return std::hypot(moved.x, moved.y) > c.loop_min_correction_m || std::fabs(moved.theta) > c.loop_min_correction_rad;
}

}  // namespace

LoopCloser::LoopCloser(const LoopClosureOptions& config, const SensorOptions& sensor, const MapOptions& map,
                       const ScanMatcherOptions& matcher)
    : config_(config), search_(config, sensor, map, matcher), graph_(config) {}

std::optional<std::vector<Pose2>> LoopCloser::on_update(const std::vector<const TrajectoryNode*>& path) {
  if (path.size() < 2) return std::nullopt;
  const std::vector<double> travel = path_travel_m(path);
  if (travel.back() - last_search_travel_m_ < config_.loop_search_every_m) return std::nullopt;

  const Stopwatch watch;
  const ClosureCandidate found = search_.find(path, travel);
  const double dt = watch.seconds();
  if (!found.searched()) return std::nullopt;  // no candidates: not a search
  last_search_travel_m_ = travel.back();
  ++stats_.searches;
  stats_.search_s += dt;
  stats_.max_search_s = std::max(stats_.max_search_s, dt);
  if (found.outcome == ClosureOutcome::kCapped) ++stats_.capped;
  if (!found.matched()) return std::nullopt;

  ++stats_.found;
  const int current = static_cast<int>(path.size()) - 1;
  const TrajectoryNode& anchor = *path[static_cast<size_t>(found.anchor)];
  LoopClosure closure;
  closure.update = path.back()->update;
  closure.anchor_update = anchor.update;
  closure.measured = found.measured;
  closure.score = found.score;
  closure.second_score = found.second_score;
  closure.pose_before = path.back()->pose;
  closure.pose_after = path.back()->pose;
  if (found.outcome == ClosureOutcome::kAmbiguous) {
    ++stats_.rejected_ambiguous;
    closures_.push_back(closure);
    return std::nullopt;
  }
  const PoseGraphEdge edge = graph_.closure_edge(found.anchor, current, found.measured);
  // Where the match puts the robot, and the correction of the world that takes it there.
  const Pose2 matched = compose(anchor.pose, found.measured);
  const Pose2 correction = compose(matched, inverse(path.back()->pose));
  const bool large = beyond_filter_reach(between(path.back()->pose, matched), config_);
  bool confirmed = false;
  if (pending_) {
    // The pending closure's correction, applied to the pose now, must agree
    // with this match: two searches, loop_search_every_m apart, saw the same shift.
    const Pose2 predicted = compose(pending_->correction, path.back()->pose);
    confirmed = std::hypot(predicted.x - matched.x, predicted.y - matched.y) <= config_.loop_confirm_m &&
                std::fabs(normalize_angle(predicted.theta - matched.theta)) <= config_.loop_confirm_rad;
    pending_->closure.accepted = confirmed;
    if (confirmed) {
      graph_.add(pending_->edge);
      ++stats_.added_to_graph;
      ++stats_.accepted;
    } else {
      ++stats_.rejected_unconfirmed;
    }
    closures_.push_back(pending_->closure);
    pending_.reset();
  }
  if (large && !confirmed) {
    // A correction beyond the filter's own reach waits for a second search
    // to agree: a corridor can match itself once, seldom twice the same way.
    closure.pose_after = matched;
    pending_ = Pending{edge, correction, closure};
    return std::nullopt;
  }
  graph_.add(edge);
  ++stats_.added_to_graph;

  std::optional<std::vector<Pose2>> poses = optimise(path).poses;
  if (!poses) {
    ++stats_.rejected_inconsistent;
    closures_.push_back(closure);
    return std::nullopt;
  }
  ++stats_.accepted;
  closure.accepted = true;
  closure.pose_after = poses->back();
  closures_.push_back(closure);
  const Pose2 moved = between(path.back()->pose, poses->back());
  if (!beyond_filter_reach(moved, config_)) return std::nullopt;  // the edge stays; the map is right as it is
  ++stats_.corrections;
  return poses;
}

std::optional<std::vector<Pose2>> LoopCloser::final_correction(const std::vector<const TrajectoryNode*>& path) {
  if (graph_.empty() || path.size() < 2) return std::nullopt;
  std::optional<std::vector<Pose2>> poses = optimise(path).poses;
  if (!poses) return std::nullopt;
  for (size_t u = 0; u < path.size(); ++u) {
    if (beyond_filter_reach(between(path[u]->pose, (*poses)[u]), config_)) {
      stats_.final_correction = true;
      return poses;
    }
  }
  return std::nullopt;
}

ClosureGraph::Result LoopCloser::optimise(const std::vector<const TrajectoryNode*>& path) {
  const Stopwatch watch;
  ClosureGraph::Result result = graph_.optimise(path);
  const double dt = watch.seconds();
  stats_.optimise_s += dt;
  stats_.max_optimise_s = std::max(stats_.max_optimise_s, dt);
  stats_.optimisations += result.optimisations;
  stats_.rejected_inconsistent += result.dropped_older;
  return result;
}

std::vector<LoopClosure> LoopCloser::take_new_closures() {
  std::vector<LoopClosure> out(closures_.begin() + static_cast<std::ptrdiff_t>(published_), closures_.end());
  published_ = closures_.size();
  return out;
}

size_t LoopCloser::memory_bytes() const {
  return graph_.memory_bytes() + closures_.capacity() * sizeof(LoopClosure);
}

}  // namespace rbpf
