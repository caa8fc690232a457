// LaserScan: one range reading z_t with the odometry u_t that came with it.
//
// This is what every source (CARMEN log, LCM, simulator) hands to the filter.
// Beam i points at start_angle_rad + i * angle_increment_rad in the laser frame.
// ranges_m holds the raw readings: NaN, inf, zero, negative and readings at or
// beyond the configured max range are all allowed here; the filter classifies
// them (see ScanPoints), so a source never needs to clean them.
#pragma once

#include <vector>

#include "core/pose.h"

namespace rbpf {

struct LaserScan {
  double timestamp_s = 0.0;     // sensor time (CARMEN ipc_timestamp)
  Pose2 odometry;               // robot pose from wheel odometry at timestamp_s
  Pose2 laser_offset;           // laser pose in the robot frame
  double start_angle_rad = 0.0;
  double angle_increment_rad = 0.0;
  std::vector<float> ranges_m;
};

}  // namespace rbpf
