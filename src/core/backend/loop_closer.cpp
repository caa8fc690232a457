#include "core/backend/loop_closer.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <unordered_set>

#include "core/matching/correlative_matcher.h"
#include "core/map/grid_map.h"
#include "core/map/scan_points.h"

namespace rbpf {
namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

double distance(const Pose2& a, const Pose2& b) { return std::hypot(a.x - b.x, a.y - b.y); }

CorrelativeMatcherParams matcher_params(const SlamConfig& c) {
  CorrelativeMatcherParams p;
  p.resolution_m = c.loop_resolution_m;
  p.blur_sigma_m = c.loop_blur_m;
  p.min_score = c.loop_min_score;
  p.uniqueness_ratio = c.loop_uniqueness_ratio;
  p.exclusion_m = c.loop_exclusion_m;
  p.max_point_range_m = c.usable_range_m;
  p.max_evaluations = static_cast<int64_t>(c.loop_max_evaluations);
  return p;
}

// Whether `moved` (a pose's change) is beyond the filter's own reach: the
// rule for rebuilding the map and for asking a closure to be confirmed.
bool beyond_filter_reach(const Pose2& moved, const SlamConfig& c) {
  return std::hypot(moved.x, moved.y) > c.loop_min_correction_m || std::fabs(moved.theta) > c.loop_min_correction_rad;
}

Eigen::Matrix3d information(double sigma_m, double sigma_rad) {
  return Eigen::Vector3d(1.0 / (sigma_m * sigma_m), 1.0 / (sigma_m * sigma_m),
                         1.0 / (sigma_rad * sigma_rad))
      .asDiagonal();
}

// Endpoints of `node`'s scan, seen from `frame` (the world when it is the identity).
template <typename Out>
void add_endpoints(const TrajectoryNode& node, const Pose2& frame, const SlamConfig& config, Out& out) {
  const ScanPoints points = make_scan_points(*node.scan, config, config);
  const Pose2 laser = between(frame, compose(node.pose, points.laser_offset));
  const double c = std::cos(laser.theta), s = std::sin(laser.theta);
  for (const BeamPoint& b : points.hits)
    out.emplace_back(laser.x + c * b.x - s * b.y, laser.y + s * b.x + c * b.y);
}

// One point per cell of size `cell_m`, the first in order: the grid and the
// query weigh every place once, however many scans saw it.
std::vector<Eigen::Vector2d> thin(const std::vector<Eigen::Vector2d>& points, double cell_m) {
  std::unordered_set<uint64_t> seen;
  std::vector<Eigen::Vector2d> out;
  out.reserve(points.size());
  for (const Eigen::Vector2d& p : points) {
    const auto ix = static_cast<int32_t>(std::floor(p.x() / cell_m));
    const auto iy = static_cast<int32_t>(std::floor(p.y() / cell_m));
    const uint64_t key = (static_cast<uint64_t>(static_cast<uint32_t>(ix)) << 32) | static_cast<uint32_t>(iy);
    if (seen.insert(key).second) out.push_back(p);
  }
  return out;
}

}  // namespace

LoopCloser::LoopCloser(const SlamConfig& config) : config_(config), matcher_(config) {}

Pose2 LoopCloser::refine(const std::vector<Eigen::Vector2d>& reference, const std::vector<Eigen::Vector2d>& query,
                         const Pose2& found) const {
  // The search is exact to a cell of its grid (0.1 m); the filter's own
  // matcher on an endpoint map of the reference at the filter's cell size
  // climbs from there to the sub-cell optimum, as each particle's match does.
  GridMap map(config_.delta_m);
  for (const Eigen::Vector2d& p : reference) map.add_endpoint(p.x(), p.y());
  ScanPoints points;
  for (const Eigen::Vector2d& p : thin(query, config_.delta_m)) points.matched.push_back({p.x(), p.y(), p.x(), p.y()});
  const MatchResult r = matcher_.match(map, found, points);
  return r.score > matcher_.score(map, found, points) ? r.pose : found;
}

std::optional<std::vector<Pose2>> LoopCloser::on_update(const std::vector<const TrajectoryNode*>& path) {
  if (path.size() < 2) return std::nullopt;
  std::vector<double> travel(path.size(), 0.0);
  for (size_t u = 1; u < path.size(); ++u)
    travel[u] = travel[u - 1] + distance(path[u - 1]->pose, path[u]->pose);
  if (travel.back() - last_search_travel_m_ < config_.loop_search_every_m) return std::nullopt;

  const Clock::time_point t0 = Clock::now();
  const std::optional<Found> found = search(path, travel);
  const double dt = seconds_since(t0);
  if (!found) return std::nullopt;  // no candidates: not a search
  last_search_travel_m_ = travel.back();
  ++stats_.searches;
  stats_.search_s += dt;
  stats_.max_search_s = std::max(stats_.max_search_s, dt);
  if (found->score <= 0.0) return std::nullopt;  // nothing scored, or capped (counted in search)

  ++stats_.found;
  const int current = static_cast<int>(path.size()) - 1;
  LoopClosure closure;
  closure.update = path.back()->update;
  closure.anchor_update = path[static_cast<size_t>(found->anchor)]->update;
  closure.measured = found->measured;
  closure.score = found->score;
  closure.second_score = found->second;
  closure.pose_before = path.back()->pose;
  closure.pose_after = path.back()->pose;
  if (!found->unique) {
    ++stats_.rejected_ambiguous;
    closures_.push_back(closure);
    return std::nullopt;
  }
  PoseGraphEdge edge;
  edge.from = found->anchor;
  edge.to = current;
  edge.measurement = found->measured;
  edge.information = information(config_.loop_sigma_m, config_.loop_sigma_rad);
  edge.robust = true;
  // Where the match puts the robot, and the correction of the world that takes it there.
  const Pose2 matched = compose(path[static_cast<size_t>(found->anchor)]->pose, found->measured);
  const Pose2 correction = compose(matched, inverse(path.back()->pose));
  const Pose2 shift = between(path.back()->pose, matched);
  const bool large = beyond_filter_reach(shift, config_);
  bool confirmed = false;
  if (pending_) {
    // The pending closure's correction, applied to the pose now, must agree
    // with this match: two searches, loop_search_every_m apart, saw the same shift.
    const Pose2 predicted = compose(pending_->correction, path.back()->pose);
    confirmed = distance(predicted, matched) <= config_.loop_confirm_m &&
                std::fabs(normalize_angle(predicted.theta - matched.theta)) <= config_.loop_confirm_rad;
    pending_->closure.accepted = confirmed;
    if (confirmed) {
      loop_edges_.push_back(pending_->edge);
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
  loop_edges_.push_back(edge);

  std::optional<std::vector<Pose2>> poses = timed_optimise(path);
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
  if (loop_edges_.empty() || path.size() < 2) return std::nullopt;
  std::optional<std::vector<Pose2>> poses = timed_optimise(path);
  if (!poses) return std::nullopt;
  for (size_t u = 0; u < path.size(); ++u) {
    if (beyond_filter_reach(between(path[u]->pose, (*poses)[u]), config_)) {
      stats_.final_correction = true;
      return poses;
    }
  }
  return std::nullopt;
}

std::optional<LoopCloser::Found> LoopCloser::search(const std::vector<const TrajectoryNode*>& path,
                                                    const std::vector<double>& travel) {
  const size_t current = path.size() - 1;
  const Pose2& here = path[current]->pose;
  const double now = travel[current];
  auto window = [&](double since) {
    return std::min(config_.loop_max_window_m, config_.loop_window_base_m + config_.loop_window_per_m * since);
  };
  struct Candidate {
    size_t node;
    double dist;
  };
  std::vector<Candidate> candidates;
  for (size_t u = 0; u < current; ++u) {
    const double since = now - travel[u];
    if (since < config_.loop_min_travel_m) break;  // travel grows along the path
    const double d = distance(path[u]->pose, here);
    if (d <= window(since)) candidates.push_back({u, d});
  }
  if (candidates.empty()) return std::nullopt;
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& a, const Candidate& b) { return a.dist < b.dist; });
  if (candidates.size() > static_cast<size_t>(config_.loop_max_reference_nodes))
    candidates.resize(static_cast<size_t>(config_.loop_max_reference_nodes));

  SearchWindow win;
  win.center = here;
  win.linear_m = 0.0;
  win.angular_rad = 0.0;
  std::vector<Eigen::Vector2d> reference;
  for (const Candidate& c : candidates) {
    const double since = now - travel[c.node];
    win.linear_m = std::max(win.linear_m, window(since));
    win.angular_rad = std::max(
        win.angular_rad,
        std::min(config_.loop_max_angle_rad, config_.loop_angle_base_rad + config_.loop_angle_per_m * since));
    add_endpoints(*path[c.node], Pose2{}, config_, reference);
  }
  std::vector<Eigen::Vector2d> query;
  for (size_t k = current + 1; k-- > 0;) {
    if (now - travel[k] > config_.loop_query_travel_m && k != current) break;
    add_endpoints(*path[k], here, config_, query);
  }
  const CorrelativeMatcherParams params = matcher_params(config_);
  // Reference points no query point can reach (beyond the window plus the
  // query's range, plus the blur) change no score: they are left out of the grid.
  const double reach = win.linear_m + params.max_point_range_m + 3.0 * params.blur_sigma_m;
  reference.erase(std::remove_if(reference.begin(), reference.end(),
                                 [&](const Eigen::Vector2d& p) {
                                   return std::fabs(p.x() - here.x) > reach || std::fabs(p.y() - here.y) > reach;
                                 }),
                  reference.end());
  const CorrelationGrid grid(thin(reference, 0.5 * params.resolution_m), params.resolution_m,
                             params.blur_sigma_m, correlation_levels(win.linear_m, params.resolution_m));
  // Two query points per search cell's width are plenty for the search; the
  // refinement below takes one per map cell.
  CorrelativeMatch m = correlative_search(grid, thin(query, 2.0 * params.resolution_m), win, params);
  Found f;
  if (m.capped) ++stats_.capped;
  if (!m.found) return f;  // a search, nothing taken (score 0)
  f.score = m.score;
  f.second = m.second_score;
  f.unique = m.unique;
  if (m.unique) m.pose = refine(reference, query, m.pose);
  // The constraint is tied to the candidate nearest to where the match puts the robot.
  size_t anchor = candidates.front().node;
  double best = distance(path[anchor]->pose, m.pose);
  for (const Candidate& c : candidates) {
    const double d = distance(path[c.node]->pose, m.pose);
    if (d < best) best = d, anchor = c.node;
  }
  f.anchor = static_cast<int>(anchor);
  f.measured = between(path[anchor]->pose, m.pose);
  return f;
}

std::optional<std::vector<Pose2>> LoopCloser::timed_optimise(const std::vector<const TrajectoryNode*>& path) {
  const Clock::time_point t0 = Clock::now();
  std::optional<std::vector<Pose2>> poses = optimise(path);
  const double dt = seconds_since(t0);
  stats_.optimise_s += dt;
  stats_.max_optimise_s = std::max(stats_.max_optimise_s, dt);
  return poses;
}

std::optional<std::vector<Pose2>> LoopCloser::optimise(const std::vector<const TrajectoryNode*>& path) {
  ++stats_.optimisations;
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
  const int first_loop = static_cast<int>(graph.edge_count());
  for (const PoseGraphEdge& e : loop_edges_) graph.add_edge(e);
  graph.optimise();
  // A closure the others contradict is dropped; if it is the newest, nothing changes.
  const double bound = config_.loop_max_residual * config_.loop_max_residual;
  std::vector<PoseGraphEdge> kept;
  bool newest_kept = true;
  for (size_t i = 0; i < loop_edges_.size(); ++i) {
    if (graph.edge_chi2(first_loop + static_cast<int>(i)) <= bound)
      kept.push_back(loop_edges_[i]);
    else if (i + 1 == loop_edges_.size())
      newest_kept = false;
  }
  if (kept.size() != loop_edges_.size()) {
    stats_.rejected_inconsistent += loop_edges_.size() - kept.size() - (newest_kept ? 0 : 1);
    loop_edges_ = std::move(kept);
    if (!newest_kept) return std::nullopt;
    return optimise(path);
  }
  return graph.poses();
}

std::vector<LoopClosure> LoopCloser::take_new_closures() {
  std::vector<LoopClosure> out(closures_.begin() + static_cast<std::ptrdiff_t>(published_), closures_.end());
  published_ = closures_.size();
  return out;
}

size_t LoopCloser::memory_bytes() const {
  return loop_edges_.capacity() * sizeof(PoseGraphEdge) + closures_.capacity() * sizeof(LoopClosure);
}

}  // namespace rbpf
