// Formatting of CARMEN log lines, the inverse of carmen_parser.h.
// Ranges with 2 decimals, poses and times with 6, as in the benchmark logs.
#pragma once

#include <string>

#include "core/common/laser_scan.h"
#include "io/log/carmen_parser.h"

namespace rbpf {

// "FLASER n r1..rn x y theta odom_x odom_y odom_theta ts host ts"; the laser
// pose triple is odometry ⊕ laser_offset. The scan must span 180 degrees
// (FLASER has no field of view).
std::string format_flaser_line(const LaserScan& scan, const std::string& host = "sim");

// "ROBOTLASER1 0 start fov resolution max_range 0.01 0 n r1..rn 0 laser_pose
// robot_pose 0 0 0 0 0 ts host ts": any start angle and increment (fov =
// (n - 1) x increment); the laser pose is odometry ⊕ laser_offset.
std::string format_robotlaser1_line(const LaserScan& scan, double max_range_m, const std::string& host = "sim");

// "ODOM x y theta tv rv accel ts host ts"
std::string format_odom_line(const OdometryRecord& odom, const std::string& host = "sim");

}  // namespace rbpf
