// Helpers of the beam search tests (beam_score_test, beam_score_f32_test):
// a double's bits, a laser frame, beams aimed at given world points, and a
// map of two diagonal tiles.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <utility>
#include <vector>

#include "core/matching/beam_score.h"
#include "core/map/grid_map.h"
#include "core/common/pose.h"
#include "core/map/scan_points.h"

namespace rbpf {
namespace test {

inline uint64_t bits(double v) {
  uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

inline BeamFrame frame_of(const Pose2& laser) {
  return {laser.x, laser.y, std::cos(laser.theta), std::sin(laser.theta)};
}

// Beams whose laser-frame endpoints are the given world points seen from
// `f`; their free-check points at 0.9 of the way.
inline std::vector<BeamPoint> beams_to(const BeamFrame& f,
                                       const std::vector<std::pair<double, double>>& w) {
  std::vector<BeamPoint> beams;
  for (const auto& [x, y] : w) {
    const double dx = x - f.x, dy = y - f.y;
    const double bx = f.c * dx + f.s * dy, by = -f.s * dx + f.c * dy;
    beams.push_back({bx, by, 0.9 * bx, 0.9 * by});
  }
  return beams;
}

// One written tile (cells 0-15 on both axes, an endpoint at each centre) and
// its diagonal neighbour (cells 16-31, endpoints 1 cm off in x and -1 cm in
// y): windows that straddle their borders read cells of tiles never written.
inline GridMap diagonal_tiles_map(double delta) {
  constexpr int kT = GridMap::kTileSize;
  GridMap map(delta);
  for (int ix = 0; ix < kT; ++ix)
    for (int iy = 0; iy < kT; ++iy) {
      map.add_endpoint(ix * delta, iy * delta);
      map.add_endpoint((ix + kT) * delta + 0.01, (iy + kT) * delta - 0.01);
    }
  return map;
}

// The centre of every cell from -2 to 2 kTileSize + 1 on both axes, x major:
// cell (ix, iy) is point (ix + 2) (2 kTileSize + 4) + iy + 2.
inline std::vector<std::pair<double, double>> diagonal_tiles_points(double delta) {
  constexpr int kT = GridMap::kTileSize;
  std::vector<std::pair<double, double>> points;
  for (int ix = -2; ix <= 2 * kT + 1; ++ix)
    for (int iy = -2; iy <= 2 * kT + 1; ++iy) points.push_back({ix * delta, iy * delta});
  return points;
}

}  // namespace test
}  // namespace rbpf
