#include "core/matching/correlative_matcher.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rbpf {
namespace {

constexpr int kMaxLevels = 8;  // blocks of up to 256 x 256 translations

// One rotation of the query: its points' cells at zero translation.
struct Rotation {
  double dtheta = 0.0;
  std::vector<Eigen::Vector2i> cells;
};

// A block of 2^level x 2^level translations whose lowest corner is (tx, ty),
// in cells from the window's centre, at rotation `rot`.
struct Candidate {
  int rot = 0;
  int tx = 0, ty = 0;
  int level = 0;
  int64_t bound = 0;  // Σ over points of the level's value: >= every score in the block
};

class Search {
 public:
  Search(const CorrelationGrid& grid, const std::vector<Rotation>& rotations, int half_cells,
         int64_t max_evaluations)
      : grid_(grid), rotations_(rotations), w_(half_cells), max_evaluations_(max_evaluations) {}

  // The best leaf scoring above `floor`, skipping translations within
  // `exclusion` cells (Chebyshev) of (ex, ey) when exclusion >= 0.
  bool run(int64_t floor, int ex, int ey, int exclusion) {
    best_ = floor;
    found_ = false;
    ex_ = ex, ey_ = ey, exclusion_ = exclusion;
    const int top = grid_.levels();
    std::vector<Candidate> first;
    const int step = 1 << top;
    for (int r = 0; r < static_cast<int>(rotations_.size()); ++r)
      for (int tx = -w_; tx <= w_; tx += step)
        for (int ty = -w_; ty <= w_; ty += step) first.push_back({r, tx, ty, top, 0});
    descend(first);
    return found_;
  }
  bool capped() const { return evaluations_ > max_evaluations_; }
  int64_t evaluations() const { return evaluations_; }
  const Candidate& best() const { return best_leaf_; }
  int64_t best_score() const { return best_; }

 private:
  bool excluded(const Candidate& c) const {
    if (exclusion_ < 0) return false;
    const int size = (1 << c.level) - 1;
    return c.tx >= ex_ - exclusion_ && c.tx + size <= ex_ + exclusion_ && c.ty >= ey_ - exclusion_ &&
           c.ty + size <= ey_ + exclusion_;
  }
  int64_t bound(const Candidate& c) {
    int64_t sum = 0;
    for (const Eigen::Vector2i& p : rotations_[static_cast<size_t>(c.rot)].cells)
      sum += grid_.value(c.level, p.x() + c.tx, p.y() + c.ty);
    evaluations_ += static_cast<int64_t>(rotations_[static_cast<size_t>(c.rot)].cells.size());
    return sum;
  }
  // Depth first, the highest bound first (ties in generation order).
  void descend(std::vector<Candidate>& candidates) {
    for (Candidate& c : candidates) c.bound = excluded(c) ? -1 : bound(c);
    std::stable_sort(candidates.begin(), candidates.end(),
                     [](const Candidate& a, const Candidate& b) { return a.bound > b.bound; });
    for (const Candidate& c : candidates) {
      if (c.bound <= best_ || capped()) return;  // sorted: no later one can do better
      if (c.level == 0) {
        best_ = c.bound;
        best_leaf_ = c;
        found_ = true;
        continue;
      }
      const int half = 1 << (c.level - 1);
      std::vector<Candidate> children;
      children.reserve(4);
      for (int dx = 0; dx <= half; dx += half)
        for (int dy = 0; dy <= half; dy += half)
          if (c.tx + dx <= w_ && c.ty + dy <= w_)
            children.push_back({c.rot, c.tx + dx, c.ty + dy, c.level - 1, 0});
      descend(children);
    }
  }

  const CorrelationGrid& grid_;
  const std::vector<Rotation>& rotations_;
  int w_;
  int64_t max_evaluations_;
  int64_t evaluations_ = 0;
  int64_t best_ = 0;
  bool found_ = false;
  Candidate best_leaf_;
  int ex_ = 0, ey_ = 0, exclusion_ = -1;
};

}  // namespace

CorrelationGrid::CorrelationGrid(const std::vector<Eigen::Vector2d>& points, double resolution_m,
                                 double blur_sigma_m, int levels)
    : resolution_m_(resolution_m) {
  levels = std::clamp(levels, 0, kMaxLevels);
  levels_.resize(static_cast<size_t>(levels) + 1);
  if (points.empty()) return;
  const int radius = std::max(1, static_cast<int>(std::ceil(3.0 * blur_sigma_m / resolution_m)));
  int xmin = std::numeric_limits<int>::max(), ymin = xmin;
  int xmax = std::numeric_limits<int>::min(), ymax = xmax;
  for (const Eigen::Vector2d& p : points) {
    xmin = std::min(xmin, cell_of(p.x())), xmax = std::max(xmax, cell_of(p.x()));
    ymin = std::min(ymin, cell_of(p.y())), ymax = std::max(ymax, cell_of(p.y()));
  }
  // Level h at cell i holds the max over cells [i, i + 2^h): cells below the
  // points' box by up to 2^h - 1 see into it, hence the low padding.
  const int pad = (1 << levels) - 1;
  x0_ = xmin - radius - pad, y0_ = ymin - radius - pad;
  width_ = xmax + radius - x0_ + 1, height_ = ymax + radius - y0_ + 1;
  const size_t cells = static_cast<size_t>(width_) * static_cast<size_t>(height_);
  std::vector<uint8_t>& base = levels_[0];
  base.assign(cells, 0);
  const double inv_two_sigma2 = 1.0 / (2.0 * blur_sigma_m * blur_sigma_m);
  for (const Eigen::Vector2d& p : points) {
    const int cx = cell_of(p.x()), cy = cell_of(p.y());
    for (int iy = cy - radius; iy <= cy + radius; ++iy)
      for (int ix = cx - radius; ix <= cx + radius; ++ix) {
        const double dx = ix * resolution_m - p.x(), dy = iy * resolution_m - p.y();
        const double v = 255.0 * std::exp(-(dx * dx + dy * dy) * inv_two_sigma2);
        uint8_t& cell = base[static_cast<size_t>(iy - y0_) * width_ + (ix - x0_)];
        cell = std::max(cell, static_cast<uint8_t>(v + 0.5));
      }
  }
  for (int h = 1; h <= levels; ++h) {
    const std::vector<uint8_t>& prev = levels_[static_cast<size_t>(h) - 1];
    std::vector<uint8_t>& cur = levels_[static_cast<size_t>(h)];
    cur.assign(cells, 0);
    const int s = 1 << (h - 1);
    auto at = [&](int i, int j) -> uint8_t {
      return i < width_ && j < height_ ? prev[static_cast<size_t>(j) * width_ + i] : 0;
    };
    for (int j = 0; j < height_; ++j)
      for (int i = 0; i < width_; ++i)
        cur[static_cast<size_t>(j) * width_ + i] =
            std::max(std::max(at(i, j), at(i + s, j)), std::max(at(i, j + s), at(i + s, j + s)));
  }
}

size_t CorrelationGrid::memory_bytes() const {
  size_t bytes = sizeof(*this);
  for (const auto& l : levels_) bytes += l.capacity();
  return bytes;
}

int correlation_levels(double linear_m, double resolution_m) {
  const double cells = 2.0 * linear_m / resolution_m + 1.0;
  return std::clamp(static_cast<int>(std::ceil(std::log2(std::max(1.0, cells)))), 0, kMaxLevels);
}

CorrelativeMatch correlative_search(const CorrelationGrid& grid,
                                    const std::vector<Eigen::Vector2d>& query,
                                    const SearchWindow& window,
                                    const CorrelativeMatcherParams& params) {
  CorrelativeMatch out;
  std::vector<Eigen::Vector2d> points;
  double range = 0.0;
  for (const Eigen::Vector2d& p : query)
    if (p.norm() <= params.max_point_range_m) {
      points.push_back(p);
      range = std::max(range, p.norm());
    }
  if (points.empty() || window.linear_m < 0.0 || window.angular_rad < 0.0) return out;

  // The angular step moves a point at rotation_range_m (or the farthest, if
  // nearer) by about one cell (Hess et al.).
  const double r = grid.resolution_m();
  range = std::min(range, params.rotation_range_m);
  const double step =
      range > r ? std::acos(std::max(-1.0, 1.0 - r * r / (2.0 * range * range))) : window.angular_rad + 1.0;
  const int n_rot = static_cast<int>(std::ceil(window.angular_rad / step));
  std::vector<Rotation> rotations;
  for (int k = -n_rot; k <= n_rot; ++k) {
    Rotation rot;
    rot.dtheta = n_rot == 0 ? 0.0 : k * (window.angular_rad / n_rot);
    const double th = window.center.theta + rot.dtheta;
    const double c = std::cos(th), s = std::sin(th);
    rot.cells.reserve(points.size());
    for (const Eigen::Vector2d& p : points)
      rot.cells.emplace_back(grid.cell_of(window.center.x + c * p.x() - s * p.y()),
                             grid.cell_of(window.center.y + s * p.x() + c * p.y()));
    rotations.push_back(std::move(rot));
  }
  const int half = static_cast<int>(std::floor(window.linear_m / r));
  const int64_t full = 255 * static_cast<int64_t>(points.size());
  Search search(grid, rotations, half, params.max_evaluations);
  // Scores are integers; "score >= min_score" is "sum > floor".
  const int64_t floor = static_cast<int64_t>(std::ceil(params.min_score * static_cast<double>(full))) - 1;
  const bool found = search.run(std::max<int64_t>(floor, 0), 0, 0, -1);
  out.evaluations = search.evaluations();
  if (search.capped()) {
    out.capped = true;
    return out;
  }
  if (!found) return out;
  const Candidate best = search.best();
  const int64_t best_sum = search.best_score();
  out.found = true;
  out.score = static_cast<double>(best_sum) / static_cast<double>(full);
  const double dtheta = rotations[static_cast<size_t>(best.rot)].dtheta;
  out.pose = {window.center.x + best.tx * r, window.center.y + best.ty * r,
              normalize_angle(window.center.theta + dtheta)};

  const int64_t rival_floor =
      static_cast<int64_t>(std::ceil(params.uniqueness_ratio * static_cast<double>(best_sum))) - 1;
  const int exclusion = static_cast<int>(std::floor(params.exclusion_m / r));
  Search second(grid, rotations, half, params.max_evaluations - out.evaluations);
  const bool rival = second.run(std::max<int64_t>(rival_floor, 0), best.tx, best.ty, exclusion);
  out.evaluations += second.evaluations();
  if (second.capped()) {  // uniqueness unproven: no match
    out.capped = true;
    out.found = false;
    return out;
  }
  out.second_score = rival ? static_cast<double>(second.best_score()) / static_cast<double>(full) : 0.0;
  out.unique = !rival;
  return out;
}

}  // namespace rbpf
