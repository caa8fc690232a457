// Hand-built worlds and paths for the loop-closing back-end's tests: walls as
// line segments, ray cast exactly, and a path of TrajectoryNodes whose scans
// are taken at the true poses while the nodes hold the poses the filter
// believed (the truth plus a drift the test chooses).
#pragma once

#include <cmath>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

#include "core/common/laser_scan.h"
#include "core/common/pose.h"
#include "core/trajectory/trajectory_tree.h"

namespace rbpf {
namespace test {

struct Wall {
  double x0, y0, x1, y1;
};

// The square room of side 2 x half_m centred on the origin.
inline std::vector<Wall> square_room(double half_m) {
  const double h = half_m;
  return {{-h, -h, h, -h}, {h, -h, h, h}, {h, h, -h, h}, {-h, h, -h, -h}};
}

// Two parallel walls at y = ±half_width_m from x = -length_m to +length_m.
inline std::vector<Wall> corridor(double half_width_m, double length_m) {
  return {{-length_m, -half_width_m, length_m, -half_width_m}, {-length_m, half_width_m, length_m, half_width_m}};
}

// The range from (x, y) along angle a to the nearest wall; +inf when none.
inline double cast(const std::vector<Wall>& world, double x, double y, double a) {
  const double dx = std::cos(a), dy = std::sin(a);
  double best = std::numeric_limits<double>::infinity();
  for (const Wall& w : world) {
    const double ex = w.x1 - w.x0, ey = w.y1 - w.y0;
    const double den = dx * ey - dy * ex;
    if (std::fabs(den) < 1e-12) continue;  // parallel
    const double t = ((w.x0 - x) * ey - (w.y0 - y) * ex) / den;  // along the ray
    const double s = ((w.x0 - x) * dy - (w.y0 - y) * dx) / den;  // along the wall
    if (t > 0.0 && s >= 0.0 && s <= 1.0 && t < best) best = t;
  }
  return best;
}

// A full-circle scan of `beams` beams taken at `truth`.
inline LaserScan wall_scan(const std::vector<Wall>& world, const Pose2& truth, int beams = 360) {
  LaserScan s;
  s.odometry = truth;
  s.start_angle_rad = -kPi;
  s.angle_increment_rad = 2 * kPi / beams;
  for (int i = 0; i < beams; ++i)
    s.ranges_m.push_back(
        static_cast<float>(cast(world, truth.x, truth.y, truth.theta + s.start_angle_rad + i * s.angle_increment_rad)));
  return s;
}

// A path of nodes, one per update, root first.
class TestPath {
 public:
  explicit TestPath(std::vector<Wall> world) : world_(std::move(world)) {}
  // A node at `believed` whose scan is taken at `truth`.
  void add(const Pose2& truth, const Pose2& believed) {
    auto scan = std::make_shared<const LaserScan>(wall_scan(world_, truth));
    auto parent = nodes_.empty() ? nullptr : nodes_.back();
    nodes_.push_back(std::make_shared<const TrajectoryNode>(believed, static_cast<int>(nodes_.size()), scan, parent));
    truth_.push_back(truth);
  }
  void add(const Pose2& truth) { add(truth, truth); }
  size_t size() const { return nodes_.size(); }
  const Pose2& truth(size_t u) const { return truth_[u]; }
  // The lineage of node `last` (the path up to it), root first.
  std::vector<const TrajectoryNode*> up_to(size_t last) const { return lineage(nodes_[last].get()); }
  std::vector<const TrajectoryNode*> all() const { return up_to(nodes_.size() - 1); }

 private:
  std::vector<Wall> world_;
  std::vector<std::shared_ptr<const TrajectoryNode>> nodes_;
  std::vector<Pose2> truth_;
};

// The true poses of a square loop in the room: from (-2, -2) along +x, +y,
// -x, -y back to (-2, -2), 0.5 m a step (8 steps a side), each heading along
// its side (a corner's pose along the side it starts); `steps` steps (32: once
// round, 33 poses, 16 m), going round again past 32.
inline std::vector<Pose2> square_loop(int steps = 32) {
  std::vector<Pose2> poses;
  const double dirs[4][2] = {{1, 0}, {0, 1}, {-1, 0}, {0, -1}};
  double x = -2.0, y = -2.0;
  for (int k = 0; k < steps; ++k) {
    const int side = (k / 8) % 4;
    poses.push_back({x, y, std::atan2(dirs[side][1], dirs[side][0])});
    x += 0.5 * dirs[side][0];
    y += 0.5 * dirs[side][1];
  }
  poses.push_back({x, y, poses.back().theta});  // the last step's heading
  return poses;
}

// `p` moved by (dx, dy) in the world: a drift the filter gathered.
inline Pose2 shifted(const Pose2& p, double dx, double dy) { return {p.x + dx, p.y + dy, p.theta}; }

}  // namespace test
}  // namespace rbpf
