// ScanMatcher: the mode search of the improved proposal and the observation
// likelihood p(z_t | m, x_t) used as the importance weight (Grisetti et al.
// 2007; GMapping's ScanMatcher).
//
// Beam score (the "endpoint" model). For a hit beam with endpoint e in the
// world, look at the (2k+1)² cells around e's cell; a cell qualifies when it is
// occupied and, with free_cell_check, the cell one free-step back along the
// beam (same kernel offset) is not. GMapping's check reads a cell half a map
// away (its offset is computed with world2map of a difference vector), so in
// effect it has none; rbpf-slam offers the check as documented but leaves it
// off by default: it makes the benchmark logs' maps worse
// (docs/design/matcher.md). With μ the mean endpoint of the nearest qualifying cell,
//     d² = |e - μ|²,
//     score(x)  = Σ_beams exp(-d² / sigma)            (beams with a match)
//     log p(z|x) = Σ_beams -d² / lsigma, or -0.5 / lsigma for a beam with no match.
// The d² of every beam come from core/matching/beam_score.h (SIMD where the target has
// it, bitwise the same as scalar), or in the armhf build from the float
// search of core/matching/beam_score_f32.h (the default window; float rounding, not
// the double's bits); the sums are taken in beam order, in double.
//
// match() climbs the score from the motion-model sample: it tries ±lstep in x
// and y and ±astep in θ, moves to the best neighbour while the score improves,
// and halves the steps when it stops improving, `iterations` times. A
// neighbour's beams are scored only until the rest could no longer lift it
// above the best score of its step (each beam adds at most 1): the same climb
// as scoring every neighbour in full, for fewer beams scored. It never
// fails: "no match" is a score of 0, and the caller keeps the prior pose when
// the score is not above minimum_score. match_best_of() climbs from each of
// several starts and keeps the highest score: a climber that starts outside
// the right optimum's basin (a window of ±kernel cells around each endpoint)
// stops at a worse one, and a second start elsewhere gives it another chance.
#pragma once

#include <initializer_list>

#include "core/map/grid_map.h"
#include "core/common/pose.h"
#include "core/map/scan_points.h"
#include "core/matching/scan_matcher_options.h"

namespace rbpf {

struct ScoreAndLikelihood {
  double score = 0.0;
  double log_likelihood = 0.0;
  int matched_beams = 0;
};

struct MatchResult {
  Pose2 pose;          // robot pose of the best score found
  double score = 0.0;  // its score
  int evaluations = 0; // poses scored
};

class ScanMatcher {
 public:
  explicit ScanMatcher(const ScanMatcherOptions& params) : p_(params) {}

  // score(x) for the robot pose x.
  double score(const GridMap& map, const Pose2& robot_pose, const ScanPoints& scan) const;

  // score(x) and log p(z | m, x) together, in one pass.
  ScoreAndLikelihood score_and_likelihood(const GridMap& map, const Pose2& robot_pose,
                                          const ScanPoints& scan) const;

  // Hill climbing from `initial` (GMapping's ScanMatcher::optimize).
  MatchResult match(const GridMap& map, const Pose2& initial, const ScanPoints& scan) const;

  // match() from each start in turn; the result of the highest score (the
  // earliest start among equal scores), with the evaluations of all climbs.
  MatchResult match_best_of(const GridMap& map, std::initializer_list<Pose2> starts,
                            const ScanPoints& scan) const;

 private:
  template <bool kLikelihood>
  ScoreAndLikelihood evaluate(const GridMap& map, const Pose2& robot_pose,
                              const ScanPoints& scan) const;

  ScanMatcherOptions p_;
};

}  // namespace rbpf
