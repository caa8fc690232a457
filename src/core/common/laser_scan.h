// LaserScan: one range reading z_t with the odometry u_t that came with it.
//
// This is what every source (CARMEN log, LCM, simulator) hands to the filter.
// Beam i points at start_angle_rad + i * angle_increment_rad in the laser frame.
// ranges_m holds the raw readings: NaN, inf, zero, negative and readings at or
// beyond the configured max range are all allowed here; the filter classifies
// them (see ScanPoints), so a source never needs to clean them.
#pragma once

#include <cmath>
#include <cstddef>
#include <vector>

#include "core/common/pose.h"

namespace rbpf {

struct LaserScan {
  double timestamp_s = 0.0;     // sensor time (CARMEN ipc_timestamp)
  Pose2 odometry;               // robot pose from wheel odometry at timestamp_s
  Pose2 laser_offset;           // laser pose in the robot frame
  double start_angle_rad = 0.0;
  double angle_increment_rad = 0.0;
  std::vector<float> ranges_m;
};

// The limits of a scan the filter accepts. Beyond them a scan is not a
// robot's but a corrupt record: poses beyond 1e7 m overflow the grid's int
// cell indices at its finest cell (0.005 m: 2e9 cells), and a laser offset of
// 1e5 m made every particle index the whole span between robot and laser.
// 1e7 m keeps UTM-like odometry (northings up to 10 000 km) usable; 10 m
// is more than any mounting offset (a log whose laser poses are corrected
// poses rather than odometry plus an offset is not a log this reads); a span
// of 4 pi leaves room for 360-degree scans whose increment was rounded up.
constexpr double kMaxOdometryCoordinate_m = 1e7;  // |x|, |y| of the odometry pose
constexpr double kMaxLaserOffset_m = 10.0;        // |x|, |y| of the laser in the robot frame
constexpr double kMaxStartAngle_rad = 6.2832;     // |start angle| (2 pi)
constexpr double kMaxScanSpan_rad = 12.5664;      // (beams - 1) x |increment| (4 pi)

namespace scan_detail {

inline bool finite_pose(const Pose2& p) {
  return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta);
}

}  // namespace scan_detail

// nullptr for a scan within the limits above with a finite time, poses and
// angles and a non-zero angle increment (every beam at one angle is not a
// scan); else what is wrong, e.g. "odometry x or y is beyond 1e7 m". This
// form takes the fields a source has before it builds the scan.
inline const char* scan_input_problem(double timestamp_s, const Pose2& odometry,
                                      const Pose2& laser_offset, double start_angle_rad,
                                      double angle_increment_rad, size_t beam_count) {
  if (!std::isfinite(timestamp_s)) return "timestamp is not finite";
  if (!scan_detail::finite_pose(odometry)) return "odometry pose is not finite";
  if (!scan_detail::finite_pose(laser_offset)) return "laser offset is not finite";
  if (!std::isfinite(start_angle_rad) || !std::isfinite(angle_increment_rad))
    return "beam angles are not finite";
  if (std::fabs(odometry.x) > kMaxOdometryCoordinate_m ||
      std::fabs(odometry.y) > kMaxOdometryCoordinate_m)
    return "odometry x or y is beyond 1e7 m";
  if (std::fabs(laser_offset.x) > kMaxLaserOffset_m || std::fabs(laser_offset.y) > kMaxLaserOffset_m)
    return "laser is more than 10 m from the robot (laser pose against robot pose: not a mounting offset)";
  if (std::fabs(start_angle_rad) > kMaxStartAngle_rad) return "start angle is beyond 2 pi";
  if (angle_increment_rad == 0.0 && beam_count > 1) return "angle increment is 0";
  const double span = beam_count == 0 ? 0.0 : static_cast<double>(beam_count - 1);
  if (std::fabs(angle_increment_rad) * span > kMaxScanSpan_rad)
    return "beams span more than 4 pi (angle increment x (beam count - 1))";
  return nullptr;
}

inline const char* scan_input_problem(const LaserScan& s) {
  return scan_input_problem(s.timestamp_s, s.odometry, s.laser_offset, s.start_angle_rad,
                            s.angle_increment_rad, s.ranges_m.size());
}

}  // namespace rbpf
