#include "core/scan_matcher.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/beam_score.h"

namespace rbpf {

ScanMatcherParams scan_matcher_params(const SlamConfig& c) {
  ScanMatcherParams p;
  p.sigma = c.sigma;
  p.lsigma = c.lsigma;
  p.kernel_size = c.kernel_size;
  p.lstep_m = c.lstep_m;
  p.astep_rad = c.astep_rad;
  p.iterations = c.iterations;
  p.free_cell_check = c.free_cell_check;
  return p;
}
namespace {

// exp(x) for the beam score. With the default kernel and sigma the argument is
// in [-0.4, 0] (a window cell's mean is at most 2 cells from the endpoint in x
// and y) and mostly in [-0.25, 0], where the degree-5 Taylor polynomial is
// within 4e-7 (relative) of exp; it is evaluated in Estrin's form, three short
// chains instead of one long one. Below -0.25 libm is used.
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
  const BeamFrame frame{lp.x, lp.y, std::cos(lp.theta), std::sin(lp.theta)};
  const BeamWindow window{p_.kernel_size, p_.free_cell_check};
  const double inv_sigma = 1.0 / p_.sigma;
  const double inv_lsigma = 1.0 / p_.lsigma;
  const double no_match_log_likelihood = -0.5 * inv_lsigma;
  constexpr double kNone = std::numeric_limits<double>::infinity();

  // d² per beam (core/beam_score.h), then the sums in beam order.
  constexpr size_t kChunk = 256;
  double d2[kChunk];
  double score = 0.0, log_likelihood = 0.0;
  int matched = 0;
  const size_t n = scan.matched.size();
  for (size_t i0 = 0; i0 < n; i0 += kChunk) {
    const size_t m = std::min(kChunk, n - i0);
    beam_best_d2(map, frame, window, scan.matched.data() + i0, m, d2);
    for (size_t j = 0; j < m; ++j) {
      if (d2[j] != kNone) {
        score += score_exp(-d2[j] * inv_sigma);
        ++matched;
        if (kLikelihood) log_likelihood -= d2[j] * inv_lsigma;
      } else if (kLikelihood) {
        log_likelihood += no_match_log_likelihood;
      }
    }
  }
  ScoreAndLikelihood out;
  out.score = score;
  out.log_likelihood = log_likelihood;
  out.matched_beams = matched;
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

MatchResult ScanMatcher::match_best_of(const GridMap& map, std::initializer_list<Pose2> starts,
                                       const ScanPoints& scan) const {
  MatchResult best;
  int evaluations = 0;
  bool first = true;
  for (const Pose2& start : starts) {
    const MatchResult r = match(map, start, scan);
    evaluations += r.evaluations;
    if (first || r.score > best.score) best = r;
    first = false;
  }
  best.evaluations = evaluations;
  return best;
}

}  // namespace rbpf
