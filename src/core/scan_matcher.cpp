#include "core/scan_matcher.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rbpf {
namespace {

// exp(x) for the beam score. With the default kernel and sigma the argument is
// in [-0.23, 0] (a cell mean at most 1.5 cells from the endpoint in x and y),
// where the degree-5 Taylor polynomial is within 4e-7 (relative) of exp; it is
// evaluated in Estrin's form, three short chains instead of one long one.
// Elsewhere libm is used.
inline double score_exp(double x) {
  if (x < -0.25) return std::exp(x);
  const double x2 = x * x;
  return (1.0 + x) + x2 * ((1.0 / 2 + x * (1.0 / 6)) + x2 * (1.0 / 24 + x * (1.0 / 120)));
}

}  // namespace

template <bool kLikelihood>
ScoreAndLikelihood ScanMatcher::evaluate(const GridMap& map, const Pose2& robot_pose,
                                         const ScanPoints& scan) const {
  const Pose2 lp = compose(robot_pose, scan.laser_offset);
  const double c = std::cos(lp.theta), s = std::sin(lp.theta);
  const double delta = map.delta_m();
  const double mean_unit = map.mean_unit_m();
  const double inv_sigma = 1.0 / p_.sigma;
  const double inv_lsigma = 1.0 / p_.lsigma;
  const double no_match_log_likelihood = -0.5 * inv_lsigma;
  const int k = p_.kernel_size;
  constexpr double kNone = std::numeric_limits<double>::infinity();

  constexpr int kMask = GridMap::kTileSize - 1;

  ScoreAndLikelihood out;
  for (const BeamPoint& b : scan.matched) {
    const double ex = lp.x + c * b.x - s * b.y;
    const double ey = lp.y + s * b.x + c * b.y;
    const int ix = map.world_to_cell(ex), iy = map.world_to_cell(ey);
    // d² from the endpoint to the mean of cell (cx, cy), or kNone if empty.
    auto cell_d2 = [&](const MapCell& cell, int cx, int cy) {
      const double mx = cx * delta + cell.mean_x * mean_unit - ex;
      const double my = cy * delta + cell.mean_y * mean_unit - ey;
      return mx * mx + my * my;
    };
    double best_d2 = kNone;
    const int lx = ix & kMask, ly = iy & kMask;
    if (!p_.free_cell_check && lx >= k && ly >= k && lx <= kMask - k && ly <= kMask - k) {
      // Fast path: the whole window lies in one tile (about 9 beams in 10).
      if (const GridMap::Tile* t = map.tile_of(ix, iy)) {
        for (int dy = -k; dy <= k; ++dy) {
          const MapCell* row = t->cells + ((ly + dy) << GridMap::kTileBits) + lx;
          for (int dx = -k; dx <= k; ++dx) {
            if (row[dx].hits == 0) continue;
            best_d2 = std::min(best_d2, cell_d2(row[dx], ix + dx, iy + dy));
          }
        }
      }
    } else {
      int fdx = 0, fdy = 0;
      if (p_.free_cell_check) {
        fdx = map.world_to_cell(lp.x + c * b.fx - s * b.fy) - ix;
        fdy = map.world_to_cell(lp.y + s * b.fx + c * b.fy) - iy;
      }
      for (int dy = -k; dy <= k; ++dy) {
        for (int dx = -k; dx <= k; ++dx) {
          const MapCell& cell = map.cell(ix + dx, iy + dy);
          if (cell.hits == 0) continue;
          if (p_.free_cell_check && map.cell(ix + dx + fdx, iy + dy + fdy).hits != 0) continue;
          best_d2 = std::min(best_d2, cell_d2(cell, ix + dx, iy + dy));
        }
      }
    }
    if (best_d2 != kNone) {
      out.score += score_exp(-best_d2 * inv_sigma);
      ++out.matched_beams;
      if (kLikelihood) out.log_likelihood -= best_d2 * inv_lsigma;
    } else if (kLikelihood) {
      out.log_likelihood += no_match_log_likelihood;
    }
  }
  return out;
}

double ScanMatcher::score(const GridMap& map, const Pose2& robot_pose,
                          const ScanPoints& scan) const {
  return evaluate<false>(map, robot_pose, scan).score;
}

ScoreAndLikelihood ScanMatcher::score_and_likelihood(const GridMap& map, const Pose2& robot_pose,
                                                     const ScanPoints& scan) const {
  return evaluate<true>(map, robot_pose, scan);
}

MatchResult ScanMatcher::match(const GridMap& map, const Pose2& initial,
                               const ScanPoints& scan) const {
  MatchResult r;
  Pose2 current = initial;
  double current_score = score(map, current, scan);
  r.evaluations = 1;
  double best_score = -1.0;
  double lstep = p_.lstep_m, astep = p_.astep_rad;
  int refinements = 0;
  int came_by = -1;  // the move that led to `current` at this step size, or -1
  do {
    if (best_score >= current_score) {  // no neighbour improved: refine the steps
      ++refinements;
      lstep *= 0.5;
      astep *= 0.5;
      came_by = -1;
    }
    best_score = current_score;
    Pose2 best_neighbour = current;
    int best_move = -1;
    const Pose2 moves[6] = {{lstep, 0, 0}, {-lstep, 0, 0}, {0, -lstep, 0},
                            {0, lstep, 0}, {0, 0, astep},  {0, 0, -astep}};
    for (int i = 0; i < 6; ++i) {
      // The reverse of the last move leads back to a pose that scored lower
      // than `current`: it cannot win, so it is not scored again.
      if (came_by >= 0 && i == (came_by ^ 1)) continue;
      const Pose2& m = moves[i];
      // Steps are taken in the map frame, as in GMapping.
      const Pose2 candidate{current.x + m.x, current.y + m.y, current.theta + m.theta};
      const double sc = score(map, candidate, scan);
      ++r.evaluations;
      if (sc > current_score) {
        current_score = sc;
        best_neighbour = candidate;
        best_move = i;
      }
    }
    current = best_neighbour;
    came_by = best_move;
  } while (current_score > best_score || refinements < p_.iterations);
  r.pose = {current.x, current.y, normalize_angle(current.theta)};
  r.score = best_score;
  return r;
}

}  // namespace rbpf
