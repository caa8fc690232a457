#include "lcm/input_decoder.h"

#include <cmath>
#include <exception>
#include <limits>

#include "bot_core/planar_lidar_t.hpp"
#include "bot_core/pose_t.hpp"

namespace rbpf {
namespace {

int64_t read_be64(const uint8_t* p) {
  uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v = (v << 8) | p[i];
  return static_cast<int64_t>(v);
}
int32_t read_be32(const uint8_t* p) {
  return static_cast<int32_t>((uint32_t{p[0]} << 24) | (uint32_t{p[1]} << 16) | (uint32_t{p[2]} << 8) | p[3]);
}

bool fingerprint_is(const uint8_t* p, size_t size, int64_t hash) { return size >= 8 && read_be64(p) == hash; }

}  // namespace

std::string decode_planar_lidar(const void* data, size_t size, LidarMessage& out) {
  const auto* p = static_cast<const uint8_t*>(data);
  if (!fingerprint_is(p, size, bot_core::planar_lidar_t::getHash()))
    return "not a bot_core.planar_lidar_t (fingerprint mismatch)";
  // Layout: hash 8, utime 8, nranges 4, ranges 4n, nintensities 4, intensities 4m, rad0 4, radstep 4.
  // The generated decoder sizes its vectors from the counts before checking
  // them against the buffer, so the counts are checked here first.
  constexpr size_t kFixed = 8 + 8 + 4 + 4 + 4 + 4;
  if (size < kFixed || size > static_cast<size_t>(std::numeric_limits<int>::max()))
    return "planar_lidar_t of " + std::to_string(size) + " bytes";
  const int64_t n = read_be32(p + 16);
  if (n < 0 || static_cast<size_t>(n) > (size - kFixed) / 4)
    return "planar_lidar_t nranges " + std::to_string(n) + " does not fit its " + std::to_string(size) + " bytes";
  const int64_t m = read_be32(p + 20 + 4 * n);
  // Compared in int64: 4 * m overflows a 32-bit size_t for m >= 2^30.
  if (m < 0 || static_cast<int64_t>(kFixed) + 4 * n + 4 * m != static_cast<int64_t>(size))
    return "planar_lidar_t nintensities " + std::to_string(m) + " does not match its " + std::to_string(size) +
           " bytes";
  bot_core::planar_lidar_t msg;
  try {
    if (msg.decode(data, 0, static_cast<int>(size)) != static_cast<int>(size)) return "undecodable planar_lidar_t";
  } catch (const std::exception& e) {  // the checks above should make this unreachable
    return std::string("undecodable planar_lidar_t (") + e.what() + ")";
  }
  if (!std::isfinite(msg.rad0) || !std::isfinite(msg.radstep))
    return "planar_lidar_t with a non-finite rad0 or radstep";
  if (n == 0) return "planar_lidar_t with no ranges";
  out.utime = msg.utime;
  out.start_angle_rad = msg.rad0;
  out.angle_increment_rad = msg.radstep;
  out.ranges_m = std::move(msg.ranges);
  return "";
}

std::string decode_pose(const void* data, size_t size, OdometryMessage& out) {
  const auto* p = static_cast<const uint8_t*>(data);
  if (!fingerprint_is(p, size, bot_core::pose_t::getHash())) return "not a bot_core.pose_t (fingerprint mismatch)";
  constexpr size_t kSize = 8 + 8 + 16 * 8;  // fixed layout: no arrays of variable length
  if (size != kSize) return "pose_t of " + std::to_string(size) + " bytes, expected " + std::to_string(kSize);
  bot_core::pose_t msg;
  if (msg.decode(data, 0, static_cast<int>(size)) != static_cast<int>(size)) return "undecodable pose_t";
  const double* q = msg.orientation;  // w, x, y, z
  for (int i = 0; i < 2; ++i)
    if (!std::isfinite(msg.pos[i])) return "pose_t with a non-finite position";
  const double norm2 = q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3];
  if (!std::isfinite(norm2) || std::fabs(norm2 - 1.0) > 1e-3)
    return "pose_t orientation is not a unit quaternion";
  out.utime = msg.utime;
  const double yaw = std::atan2(2.0 * (q[0] * q[3] + q[1] * q[2]), 1.0 - 2.0 * (q[2] * q[2] + q[3] * q[3]));
  out.pose = {msg.pos[0], msg.pos[1], yaw};
  return "";
}

}  // namespace rbpf
