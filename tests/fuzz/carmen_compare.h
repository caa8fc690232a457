// Bitwise comparison of parser outputs (NaN equals NaN), for the CARMEN fuzz
// targets.
#pragma once

#include <cmath>

#include "core/common/laser_scan.h"
#include "io/log/carmen_parser.h"

namespace rbpf::fuzz {

template <typename T>
bool same_value(T a, T b) {
  return a == b || (std::isnan(a) && std::isnan(b));
}

inline bool same(const Pose2& a, const Pose2& b) {
  return same_value(a.x, b.x) && same_value(a.y, b.y) && same_value(a.theta, b.theta);
}

inline bool same(const LaserScan& a, const LaserScan& b) {
  if (a.ranges_m.size() != b.ranges_m.size()) return false;
  for (size_t i = 0; i < a.ranges_m.size(); ++i)
    if (!same_value(a.ranges_m[i], b.ranges_m[i])) return false;
  return same_value(a.timestamp_s, b.timestamp_s) && same(a.odometry, b.odometry) &&
         same(a.laser_offset, b.laser_offset) && same_value(a.start_angle_rad, b.start_angle_rad) &&
         same_value(a.angle_increment_rad, b.angle_increment_rad);
}

inline bool same(const OdometryRecord& a, const OdometryRecord& b) {
  return same_value(a.timestamp_s, b.timestamp_s) && same(a.pose, b.pose) &&
         same_value(a.tv_mps, b.tv_mps) && same_value(a.rv_radps, b.rv_radps);
}

}  // namespace rbpf::fuzz
