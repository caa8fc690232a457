#include "core/backend/closure_search.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_set>

#include <Eigen/Core>

#include "core/map/grid_map.h"
#include "core/map/scan_points.h"
#include "core/matching/correlative_matcher.h"

namespace rbpf {
namespace {

double distance(const Pose2& a, const Pose2& b) { return std::hypot(a.x - b.x, a.y - b.y); }

CorrelativeMatcherParams matcher_params(const LoopClosureOptions& c, const SensorOptions& sensor) {
  CorrelativeMatcherParams p;
  p.resolution_m = c.loop_resolution_m;
  p.blur_sigma_m = c.loop_blur_m;
  p.min_score = c.loop_min_score;
  p.uniqueness_ratio = c.loop_uniqueness_ratio;
  p.exclusion_m = c.loop_exclusion_m;
  p.max_point_range_m = sensor.usable_range_m;
  p.max_evaluations = static_cast<int64_t>(c.loop_max_evaluations);
  return p;
}

// Endpoints of `node`'s scan, seen from `frame` (the world when it is the identity).
void add_endpoints(const TrajectoryNode& node, const Pose2& frame, const SensorOptions& sensor, const MapOptions& map,
                   std::vector<Eigen::Vector2d>& out) {
  const ScanPoints points = make_scan_points(*node.scan, sensor, map);
  const LaserFrame laser(between(frame, compose(node.pose, points.laser_offset)));
  for (const BeamPoint& b : points.hits) out.emplace_back(laser.endpoint_x(b), laser.endpoint_y(b));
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

// `found` climbed to the sub-cell optimum of `query` on `reference`: the
// search is exact to a cell of its grid, and the filter's own matcher on an
// endpoint map of the reference at the filter's cell size climbs from there,
// as each particle's match does.
Pose2 refine(const ScanMatcher& matcher, double cell_m, const std::vector<Eigen::Vector2d>& reference,
             const std::vector<Eigen::Vector2d>& query, const Pose2& found) {
  GridMap map(cell_m);
  for (const Eigen::Vector2d& p : reference) map.add_endpoint(p.x(), p.y());
  ScanPoints points;
  for (const Eigen::Vector2d& p : thin(query, cell_m)) points.matched.push_back({p.x(), p.y(), p.x(), p.y()});
  const MatchResult r = matcher.match(map, found, points);
  return r.score > matcher.score(map, found, points) ? r.pose : found;
}

}  // namespace

std::vector<double> path_travel_m(const std::vector<const TrajectoryNode*>& path) {
  std::vector<double> travel(path.size(), 0.0);
  for (size_t u = 1; u < path.size(); ++u)
    travel[u] = travel[u - 1] + distance(path[u - 1]->pose, path[u]->pose);
  return travel;
}

ClosureSearch::ClosureSearch(const LoopClosureOptions& config, const SensorOptions& sensor, const MapOptions& map,
                             const ScanMatcherOptions& matcher)
    : config_(config), sensor_(sensor), map_(map), matcher_(matcher) {}

ClosureCandidate ClosureSearch::find(const std::vector<const TrajectoryNode*>& path,
                                     const std::vector<double>& travel) const {
  ClosureCandidate out;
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
  if (candidates.empty()) return out;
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
    add_endpoints(*path[c.node], Pose2{}, sensor_, map_, reference);
  }
  std::vector<Eigen::Vector2d> query;
  for (size_t k = current + 1; k-- > 0;) {
    if (now - travel[k] > config_.loop_query_travel_m && k != current) break;
    add_endpoints(*path[k], here, sensor_, map_, query);
  }
  const CorrelativeMatcherParams params = matcher_params(config_, sensor_);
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
  // refinement takes one per map cell.
  CorrelativeMatch m = correlative_search(grid, thin(query, 2.0 * params.resolution_m), win, params);
  if (m.capped) {
    out.outcome = ClosureOutcome::kCapped;
    return out;
  }
  if (!m.found) {
    out.outcome = ClosureOutcome::kBelowScore;
    return out;
  }
  out.outcome = m.unique ? ClosureOutcome::kFound : ClosureOutcome::kAmbiguous;
  out.score = m.score;
  out.second_score = m.second_score;
  if (m.unique) m.pose = refine(matcher_, map_.delta_m, reference, query, m.pose);
  size_t anchor = candidates.front().node;
  double best = distance(path[anchor]->pose, m.pose);
  for (const Candidate& c : candidates) {
    const double d = distance(path[c.node]->pose, m.pose);
    if (d < best) best = d, anchor = c.node;
  }
  out.anchor = static_cast<int>(anchor);
  out.measured = between(path[anchor]->pose, m.pose);
  return out;
}

}  // namespace rbpf
