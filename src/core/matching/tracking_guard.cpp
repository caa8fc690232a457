#include "core/matching/tracking_guard.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "core/matching/correlative_matcher.h"

namespace rbpf {
namespace {

// Every recorded endpoint (a cell's mean) of `map` within `half_m` of (cx, cy),
// per axis: the reference of the search. One per cell, as the map keeps them.
std::vector<Eigen::Vector2d> endpoints_near(const GridMap& map, double cx, double cy, double half_m) {
  constexpr int kTile = GridMap::kTileSize;
  const int x0 = map.world_to_cell(cx - half_m), x1 = map.world_to_cell(cx + half_m);
  const int y0 = map.world_to_cell(cy - half_m), y1 = map.world_to_cell(cy + half_m);
  std::vector<Eigen::Vector2d> out;
  for (int ty = y0 >> GridMap::kTileBits; ty <= (y1 >> GridMap::kTileBits); ++ty)
    for (int tx = x0 >> GridMap::kTileBits; tx <= (x1 >> GridMap::kTileBits); ++tx) {
      const GridMap::Tile* tile = map.tile_of(tx * kTile, ty * kTile);
      if (!tile) continue;
      for (int j = 0; j < kTile; ++j)
        for (int i = 0; i < kTile; ++i) {
          const MapCell& c = tile->cells[(j << GridMap::kTileBits) | i];
          const int ix = tx * kTile + i, iy = ty * kTile + j;
          if (c.hits == 0 || ix < x0 || ix > x1 || iy < y0 || iy > y1) continue;
          out.emplace_back(map.cell_centre(ix) + map.mean_dx_m(c), map.cell_centre(iy) + map.mean_dy_m(c));
        }
    }
  return out;
}

}  // namespace

TrackingGuard::TrackingGuard(const TrackingGuardOptions& c, const SensorOptions& sensor,
                             const MapOptions& map)
    : enabled_(c.tracking_guard),
      score_ratio_(c.guard_score_ratio),
      turn_rate_rad_s_(c.guard_turn_rate_rad_s),
      linear_m_(c.guard_linear_m),
      angular_rad_(c.guard_angular_rad),
      range_m_(std::min(c.guard_max_range_m, sensor.usable_range_m)),
      min_gain_(c.guard_min_gain),
      resolution_m_(map.delta_m) {}

double TrackingGuard::score_fraction(double score, const ScanPoints& scan) {
  return scan.matched.empty() ? 0.0 : score / static_cast<double>(scan.matched.size());
}

bool TrackingGuard::due(double score_fraction, double turn_rate_rad_s) const {
  if (!enabled_) return false;
  if (turn_rate_rad_s_ > 0.0 && turn_rate_rad_s >= turn_rate_rad_s_) return true;
  return typical_.below(score_fraction, score_ratio_);
}

MatchResult TrackingGuard::search(const ScanMatcher& matcher, const GridMap& map, const Pose2& prediction,
                                  const ScanPoints& scan) const {
  MatchResult none;
  none.pose = prediction;
  // The scan's endpoints in the robot frame: the search finds the robot's pose.
  const LaserFrame laser(scan.laser_offset);
  std::vector<Eigen::Vector2d> query;
  query.reserve(scan.matched.size());
  for (const BeamPoint& b : scan.matched) query.emplace_back(laser.endpoint_x(b), laser.endpoint_y(b));

  CorrelativeMatcherParams params;
  params.resolution_m = resolution_m_;
  params.blur_sigma_m = resolution_m_;
  params.min_score = 0.0;                // the filter's matcher's score decides
  params.exclusion_m = 4.0 * linear_m_;  // beyond the window: no rival search
  params.max_point_range_m = range_m_;
  params.rotation_range_m = range_m_;
  params.max_evaluations = 50'000'000;
  const double reach = linear_m_ + range_m_ + 3.0 * params.blur_sigma_m;
  const std::vector<Eigen::Vector2d> reference = endpoints_near(map, prediction.x, prediction.y, reach);
  if (reference.empty()) return none;
  const CorrelationGrid grid(reference, params.resolution_m, params.blur_sigma_m,
                             correlation_levels(linear_m_, params.resolution_m));
  SearchWindow window;
  window.center = prediction;
  window.linear_m = linear_m_;
  window.angular_rad = angular_rad_;
  const CorrelativeMatch m = correlative_search(grid, query, window, params);
  if (!m.found) return none;
  return matcher.match(map, m.pose, scan);
}

bool TrackingGuard::beats(double climb_score, double search_score) const {
  return search_score > (1.0 + min_gain_) * climb_score;
}

}  // namespace rbpf
