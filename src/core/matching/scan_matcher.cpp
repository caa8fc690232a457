#include "core/matching/scan_matcher.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include "core/matching/beam_score.h"
#include "core/matching/beam_score_f32.h"

namespace rbpf {

namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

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

// The laser's frame for the robot pose x: x ⊕ laser_offset, its heading's
// cosine and sine.
BeamFrame laser_frame(const Pose2& robot_pose, const Pose2& laser_offset) {
  const Pose2 lp = compose(robot_pose, laser_offset);
  return {lp.x, lp.y, std::cos(lp.theta), std::sin(lp.theta)};
}

// The climb's scoring. A neighbour is only worth scoring in full if it can
// beat the best score of its step, and every beam adds at most 1 to a score
// (exp of a number <= 0): once the terms so far plus one per beam left are
// below that score, the neighbour has lost, and its remaining beams are not
// scored. The beams are scored worst first, by their terms at the step's
// pose (a neighbour's terms are close to them), so that the bound falls
// fastest: the current pose's deficit sits in its worst beams, and once they
// are scored the neighbour must keep up on the good ones. A neighbour scored
// in full gets the same score as ScanMatcher::score(): its terms are summed
// in scan order. (docs/BOARDS.md: how many beams this leaves unscored.)
class ClimbScorer {
 public:
  ClimbScorer(const GridMap& map, const ScanPoints& scan, const ScanMatcherOptions& p)
      : map_(map),
        scan_(scan),
        window_{p.kernel_size, p.free_cell_check},
        in_float_(kMatchInSinglePrecision && beam_f32_covers(window_)),
        inv_sigma_(1.0 / p.sigma),
        n_(scan.matched.size()),
        beams_(in_float_ ? std::vector<BeamPoint>() : scan.matched),
        index_(n_),
        terms_(n_),
        kept_(n_),
        scratch_(n_) {
    for (size_t i = 0; i < n_; ++i) index_[i] = static_cast<uint32_t>(i);
    if (in_float_) {
      scan_f32_.resize(n_);
      beams_in_cells(scan.matched.data(), n_, map.delta_m(), scan_f32_.data());
      beams_f32_ = scan_f32_;
    }
  }

  // The score of the climb's first pose, which becomes the step's pose.
  double start(const Pose2& pose) {
    const double score = score_terms(pose, -kInfinity, kChunk, terms_.data());
    order_worst_first();
    return score;
  }

  // The score of a neighbour where it is above must_beat; elsewhere a number
  // <= must_beat. keep() after a neighbour above it keeps its terms.
  double neighbour(const Pose2& pose, double must_beat) {
    return score_terms(pose, must_beat, kBoundedChunk, scratch_.data());
  }
  void keep() { std::swap(scratch_, kept_); }

  // The kept neighbour becomes the step's pose: the beams are reordered by
  // its terms, worst first.
  void take_kept() {
    std::swap(kept_, terms_);
    order_worst_first();
  }

 private:
  static constexpr size_t kChunk = 256;        // beams per beam_best_d2 call
  static constexpr size_t kBoundedChunk = 8;  // ... where the score may stop early
  static constexpr int kBuckets = 256;        // the terms, in [0, 1], are sorted to 1/kBuckets

  double score_terms(const Pose2& pose, double must_beat, size_t chunk, double* terms) {
    const BeamFrame frame = laser_frame(pose, scan_.laser_offset);
    // The sums below round by under n² ulps of 1 each; the margin keeps a
    // neighbour whose exact score could reach must_beat.
    const double cannot_beat = must_beat - 1e-9 * static_cast<double>(n_ + 1);
    const BeamFrameF32 frame_f32 = in_float_ ? beam_frame_f32(map_, frame) : BeamFrameF32{};
    double d2[kChunk];
    double partial = 0.0;  // the terms so far, in the order scored
    for (size_t j0 = 0; j0 < n_; j0 += chunk) {
      if (partial + static_cast<double>(n_ - j0) < cannot_beat) return partial;
      const size_t m = std::min(chunk, n_ - j0);
      if (in_float_) beam_best_d2_f32(map_, frame_f32, beams_f32_.data() + j0, m, d2);
      else beam_best_d2(map_, frame, window_, beams_.data() + j0, m, d2);
      for (size_t j = 0; j < m; ++j) {
        const double t = d2[j] != kInfinity ? score_exp(-d2[j] * inv_sigma_) : 0.0;
        terms[index_[j0 + j]] = t;
        partial += t;
      }
    }
    double score = 0.0;  // in scan order, as ScanMatcher::score sums
    for (size_t i = 0; i < n_; ++i) score += terms[i];
    return score;
  }

  // index_ and beams_ by terms_, ascending (a counting sort into kBuckets;
  // scan order within a bucket).
  void order_worst_first() {
    int start[kBuckets + 1] = {};
    auto bucket = [](double t) { return std::min(kBuckets - 1, static_cast<int>(t * kBuckets)); };
    for (size_t i = 0; i < n_; ++i) ++start[bucket(terms_[i]) + 1];
    for (int b = 0; b < kBuckets; ++b) start[b + 1] += start[b];
    for (size_t i = 0; i < n_; ++i) {
      const size_t j = static_cast<size_t>(start[bucket(terms_[i])]++);
      index_[j] = static_cast<uint32_t>(i);
      if (in_float_) beams_f32_[j] = scan_f32_[i];
      else beams_[j] = scan_.matched[i];
    }
  }

  const GridMap& map_;
  const ScanPoints& scan_;
  const BeamWindow window_;
  const bool in_float_;  // the float search (core/matching/beam_score_f32.h), on armhf
  const double inv_sigma_;
  const size_t n_;
  std::vector<BeamPoint> beams_;   // scan_.matched in the order scored (double search; else empty)
  std::vector<BeamPointF> scan_f32_;   // scan_.matched in cells (float search)
  std::vector<BeamPointF> beams_f32_;  // ... in the order scored
  std::vector<uint32_t> index_;    // beams_[j] is scan_.matched[index_[j]]
  std::vector<double> terms_;      // the terms at the step's pose, in scan order
  std::vector<double> kept_;       // ... of the best neighbour so far
  std::vector<double> scratch_;    // ... of the neighbour being scored
};

}  // namespace

template <bool kLikelihood>
ScoreAndLikelihood ScanMatcher::evaluate(const GridMap& map, const Pose2& robot_pose,
                                         const ScanPoints& scan) const {
  const BeamFrame frame = laser_frame(robot_pose, scan.laser_offset);
  const BeamWindow window{p_.kernel_size, p_.free_cell_check};
  const double inv_sigma = 1.0 / p_.sigma;
  const double inv_lsigma = 1.0 / p_.lsigma;
  const double no_match_log_likelihood = -0.5 * inv_lsigma;

  // d² per beam (core/matching/beam_score.h; in float on armhf, core/matching/beam_score_f32.h),
  // then the sums in beam order.
  constexpr size_t kChunk = 256;
  const bool in_float = kMatchInSinglePrecision && beam_f32_covers(window);
  const BeamFrameF32 frame_f32 = in_float ? beam_frame_f32(map, frame) : BeamFrameF32{};
  double d2[kChunk];
  BeamPointF beams_f32[kChunk];
  double score = 0.0, log_likelihood = 0.0;
  int matched = 0;
  const size_t n = scan.matched.size();
  for (size_t i0 = 0; i0 < n; i0 += kChunk) {
    const size_t m = std::min(kChunk, n - i0);
    if (in_float) {
      beams_in_cells(scan.matched.data() + i0, m, map.delta_m(), beams_f32);
      beam_best_d2_f32(map, frame_f32, beams_f32, m, d2);
    } else {
      beam_best_d2(map, frame, window, scan.matched.data() + i0, m, d2);
    }
    for (size_t j = 0; j < m; ++j) {
      if (d2[j] != kInfinity) {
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
  ClimbScorer scorer(map, scan, p_);
  Pose2 current = initial;
  double current_score = scorer.start(current);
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
      const double sc = scorer.neighbour(candidate, current_score);
      ++r.evaluations;
      if (sc > current_score) {
        current_score = sc;
        best_neighbour = candidate;
        best_move = i;
        scorer.keep();
      }
    }
    current = best_neighbour;
    if (best_move >= 0) scorer.take_kept();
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
