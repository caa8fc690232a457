// Decoders for the messages `rbpf-slam live` takes in: bot_core.planar_lidar_t
// (laser) and bot_core.pose_t (odometry). Every input is untrusted: sizes are
// checked against the buffer before anything is allocated, and a message is
// refused (with the reason) for a foreign type, a wrong length, non-finite
// angles, time or pose, or an orientation that is not a unit quaternion.
// Ranges themselves may be anything (NaN, inf, <= 0): the filter classifies them.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/common/pose.h"

namespace rbpf {

struct LidarMessage {
  int64_t utime = 0;
  double start_angle_rad = 0.0;
  double angle_increment_rad = 0.0;
  std::vector<float> ranges_m;
};

struct OdometryMessage {
  int64_t utime = 0;
  Pose2 pose;  // x, y and the heading (yaw) of the orientation
};

// Each returns "" on success, else why the message was refused.
std::string decode_planar_lidar(const void* data, size_t size, LidarMessage& out);
std::string decode_pose(const void* data, size_t size, OdometryMessage& out);

// Microseconds <-> seconds as rbpf-slam converts them everywhere.
inline int64_t utime_of(double seconds) { return static_cast<int64_t>(seconds * 1e6 + (seconds >= 0 ? 0.5 : -0.5)); }
inline double seconds_of(int64_t utime) { return static_cast<double>(utime) * 1e-6; }

}  // namespace rbpf
