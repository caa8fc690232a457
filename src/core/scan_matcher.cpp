#include "core/scan_matcher.h"

#include <cmath>
#include <limits>

namespace rbpf {

template <bool kLikelihood>
ScoreAndLikelihood ScanMatcher::evaluate(const GridMap& map, const Pose2& robot_pose,
                                         const ScanPoints& scan) const {
  const Pose2 lp = compose(robot_pose, scan.laser_offset);
  const double c = std::cos(lp.theta), s = std::sin(lp.theta);
  const double delta = map.delta_m();
  const double inv_sigma = 1.0 / p_.sigma;
  const double inv_lsigma = 1.0 / p_.lsigma;
  const double no_match_log_likelihood = -0.5 * inv_lsigma;
  const int k = p_.kernel_size;
  constexpr double kNone = std::numeric_limits<double>::infinity();

  ScoreAndLikelihood out;
  for (const BeamPoint& b : scan.matched) {
    const double ex = lp.x + c * b.x - s * b.y;
    const double ey = lp.y + s * b.x + c * b.y;
    const int ix = map.world_to_cell(ex), iy = map.world_to_cell(ey);
    const int fdx = map.world_to_cell(lp.x + c * b.fx - s * b.fy) - ix;
    const int fdy = map.world_to_cell(lp.y + s * b.fx + c * b.fy) - iy;
    double best_d2 = kNone;
    for (int dy = -k; dy <= k; ++dy) {
      for (int dx = -k; dx <= k; ++dx) {
        const MapCell& cell = map.cell(ix + dx, iy + dy);
        if (cell.hits == 0) continue;
        if (p_.free_cell_check && map.cell(ix + dx + fdx, iy + dy + fdy).hits != 0) continue;
        const double mx = (ix + dx) * delta + cell.mean_dx - ex;
        const double my = (iy + dy) * delta + cell.mean_dy - ey;
        const double d2 = mx * mx + my * my;
        if (d2 < best_d2) best_d2 = d2;
      }
    }
    if (best_d2 != kNone) {
      out.score += std::exp(-best_d2 * inv_sigma);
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
  do {
    if (best_score >= current_score) {  // no neighbour improved: refine the steps
      ++refinements;
      lstep *= 0.5;
      astep *= 0.5;
    }
    best_score = current_score;
    Pose2 best_neighbour = current;
    const Pose2 moves[6] = {{lstep, 0, 0}, {-lstep, 0, 0}, {0, -lstep, 0},
                            {0, lstep, 0}, {0, 0, astep},  {0, 0, -astep}};
    for (const Pose2& m : moves) {
      // Steps are taken in the map frame, as in GMapping.
      const Pose2 candidate{current.x + m.x, current.y + m.y, current.theta + m.theta};
      const double sc = score(map, candidate, scan);
      ++r.evaluations;
      if (sc > current_score) {
        current_score = sc;
        best_neighbour = candidate;
      }
    }
    current = best_neighbour;
  } while (current_score > best_score || refinements < p_.iterations);
  r.pose = {current.x, current.y, normalize_angle(current.theta)};
  r.score = best_score;
  return r;
}

}  // namespace rbpf
