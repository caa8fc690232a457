// CorrelativeMatcher: a wide, exhaustive scan-to-map search, for loop
// closures and for re-localising where the filter's hill climb is lost.
//
// Olson (2009, "Real-time correlative scan matching") scores every pose of a
// window (x, y, θ) by how well the scan's points fall on a blurred grid of the
// reference points, and finds the best one by branch and bound: for a block of
// 2^h x 2^h translations, the sum over points of the grid's maximum over the
// block is an upper bound of every translation in it, so a block whose bound
// is below the best score found so far is never opened (the precomputed
// multi-resolution grids of Hess et al. 2016, "Real-time loop closure in 2D
// LIDAR SLAM"). The answer is the exact maximum over the discretised window,
// found in a small fraction of its evaluations when the match is good.
//
// Scores are in [0, 1]: the mean over query points of the grid value at the
// point, where a cell's value is exp(-d² / 2σ²) for d the distance from its
// centre to the nearest reference point within 3σ (0 beyond).
//
// "No match" is a normal result (found = false): nothing reached min_score, or
// the search met its evaluation cap before it could prove its best (a capped
// search reports nothing: a loop closure that is not the best is worse than
// none). Uniqueness: a second search, outside `exclusion_m` of the best
// translation, looks for another pose scoring at least uniqueness_ratio times
// the best; a corridor that matches itself along its length finds one.
//
// Deterministic: serial, integer scores, ties broken by search order.
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/common/pose.h"

namespace rbpf {

struct CorrelativeMatcherParams {
  double resolution_m = 0.1;      // grid cell and translation step
  double blur_sigma_m = 0.1;      // σ of the grid's blur around each reference point
  double min_score = 0.5;         // the best must score at least this
  double uniqueness_ratio = 0.9;  // another pose scoring >= ratio x best makes the best ambiguous
  double exclusion_m = 1.0;       // "another pose": its translation more than this from the best's
  double max_point_range_m = 30.0;  // query points farther from the query origin are dropped
  // The angular step moves a point this far from the origin by one cell
  // (farther points move more; the blur and a refinement after the search
  // take that up): fewer rotations than a step sized for the farthest point.
  double rotation_range_m = 20.0;
  int64_t max_evaluations = 60'000'000;  // point lookups per search (both passes): the time bound
};

// The reference: a blurred grid over reference points (world frame) and its
// max-pooled levels 1..levels (level h: the max over 2^h x 2^h cells).
class CorrelationGrid {
 public:
  CorrelationGrid(const std::vector<Eigen::Vector2d>& points, double resolution_m,
                  double blur_sigma_m, int levels);
  double resolution_m() const { return resolution_m_; }
  int levels() const { return static_cast<int>(levels_.size()) - 1; }
  // floor(w / resolution + 0.5): cell i is centred on i * resolution.
  int cell_of(double w) const { return static_cast<int>(std::floor(w / resolution_m_ + 0.5)); }
  // Level h's value at cell (ix, iy): 0..255; 0 outside the grid.
  int value(int level, int ix, int iy) const {
    const int i = ix - x0_, j = iy - y0_;
    if (static_cast<unsigned>(i) >= static_cast<unsigned>(width_) ||
        static_cast<unsigned>(j) >= static_cast<unsigned>(height_))
      return 0;
    return levels_[static_cast<size_t>(level)][static_cast<size_t>(j) * width_ + i];
  }
  size_t memory_bytes() const;

 private:
  double resolution_m_;
  int x0_ = 0, y0_ = 0, width_ = 0, height_ = 0;  // cells, the low padding included
  std::vector<std::vector<uint8_t>> levels_;
};

// Poses searched: center ⊕ (tx, ty, dθ) in the world frame with |tx|, |ty| <=
// linear_m and |dθ| <= angular_rad (the query is rotated about its origin).
struct SearchWindow {
  Pose2 center;
  double linear_m = 1.0;
  double angular_rad = 0.1;
};

struct CorrelativeMatch {
  bool found = false;          // best scored >= min_score within the evaluation cap
  bool capped = false;         // the search stopped at max_evaluations
  Pose2 pose;                  // the query origin's pose in the world at the best score
  double score = 0.0;
  double second_score = 0.0;   // the best outside the exclusion, when >= ratio x score; else 0
  bool unique = false;         // found, and no second pose within the ratio
  int64_t evaluations = 0;     // point lookups made
};

// Levels a grid needs for a window of half-width linear_m (about log2 of its cells).
int correlation_levels(double linear_m, double resolution_m);

// Searches `window` for the pose of `query` (points in the query's own frame)
// on `grid`. An empty query or window finds nothing.
CorrelativeMatch correlative_search(const CorrelationGrid& grid,
                                    const std::vector<Eigen::Vector2d>& query,
                                    const SearchWindow& window,
                                    const CorrelativeMatcherParams& params);

}  // namespace rbpf
