// Fuzz target: the decoders of the messages `rbpf-slam live` accepts from the
// network, bot_core.planar_lidar_t (laser) and bot_core.pose_t (odometry).
//
// Both see every input, as a foreign message on either channel would. A
// refusal is a non-empty reason; an accepted message must be what the
// generated code decodes from the same bytes, with finite angles / pose and
// no more beams than the buffer can hold.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

#include "bot_core/planar_lidar_t.hpp"
#include "fuzz_util.h"
#include "lcm/input_decoder.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  rbpf::LidarMessage lidar;
  if (rbpf::decode_planar_lidar(data, size, lidar).empty()) {
    FUZZ_CHECK(!lidar.ranges_m.empty() && lidar.ranges_m.size() <= size / 4, std::to_string(lidar.ranges_m.size()));
    FUZZ_CHECK(std::isfinite(lidar.start_angle_rad) && std::isfinite(lidar.angle_increment_rad), "angles");
    bot_core::planar_lidar_t m;
    FUZZ_CHECK(m.decode(data, 0, static_cast<int>(size)) == static_cast<int>(size), "generated decoder disagrees");
    FUZZ_CHECK(m.utime == lidar.utime && m.ranges.size() == lidar.ranges_m.size(), "fields differ");
  }
  rbpf::OdometryMessage odom;
  if (rbpf::decode_pose(data, size, odom).empty()) {
    FUZZ_CHECK(size == 144, std::to_string(size));
    FUZZ_CHECK(std::isfinite(odom.pose.x) && std::isfinite(odom.pose.y) && std::isfinite(odom.pose.theta), "pose");
    FUZZ_CHECK(std::fabs(odom.pose.theta) <= 3.15, std::to_string(odom.pose.theta));
  }
  return 0;
}
