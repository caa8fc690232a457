// A synthetic world for filter tests: a 10 m x 10 m square room (walls at
// x = ±5 and y = ±5), ray cast analytically, with perfect odometry.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "core/common/laser_scan.h"
#include "core/common/pose.h"

namespace rbpf {
namespace test {

inline constexpr double kHalfRoom = 5.0;

// Distance from (x, y) along angle a to the room's walls (the point is inside).
inline double room_range(double x, double y, double a) {
  const double c = std::cos(a), s = std::sin(a);
  double r = std::numeric_limits<double>::infinity();
  if (c > 1e-12) r = std::min(r, (kHalfRoom - x) / c);
  if (c < -1e-12) r = std::min(r, (-kHalfRoom - x) / c);
  if (s > 1e-12) r = std::min(r, (kHalfRoom - y) / s);
  if (s < -1e-12) r = std::min(r, (-kHalfRoom - y) / s);
  return r;
}

// A full-circle scan of `beams` beams (360: one per degree), starting behind
// the robot, taken at `pose`, which is also its odometry.
inline LaserScan room_scan(const Pose2& pose, double timestamp_s, int beams = 360) {
  LaserScan s;
  s.timestamp_s = timestamp_s;
  s.odometry = pose;
  s.start_angle_rad = -kPi;
  s.angle_increment_rad = 2 * kPi / beams;
  for (int i = 0; i < beams; ++i)
    s.ranges_m.push_back(static_cast<float>(
        room_range(pose.x, pose.y, pose.theta + s.start_angle_rad + i * s.angle_increment_rad)));
  return s;
}

// `n` scans driving along +x from (-3, -1) at `step` metres per scan, 0.1 s apart.
inline std::vector<LaserScan> straight_run(int n, double step = 0.2, int beams = 360) {
  std::vector<LaserScan> scans;
  for (int k = 0; k < n; ++k)
    scans.push_back(room_scan({-3.0 + step * k, -1.0, 0.0}, 10.0 + 0.1 * k, beams));
  return scans;
}

}  // namespace test
}  // namespace rbpf
