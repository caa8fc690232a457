// carmen2lcm LOG OUT.lcmlog: a CARMEN log as an LCM log of laser
// (bot_core.planar_lidar_t on LIDAR) and odometry (bot_core.pose_t on POSE),
// for `lcm-logplayer OUT.lcmlog` into `rbpf-slam live`.
//
// Every scan becomes a pose_t with the scan's odometry followed by the
// planar_lidar_t, both stamped with the scan's time, so `live` pairs them
// exactly as `map` reads them from the CARMEN line. Scans are read by the same
// CarmenReader as `rbpf-slam map`; a scan whose laser is offset from the robot
// is refused (live takes one fixed --laser-offset).
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include <lcm/lcm-cpp.hpp>

#include "bot_core/planar_lidar_t.hpp"
#include "bot_core/pose_t.hpp"
#include "io/carmen_reader.h"
#include "lcm/input_decoder.h"

namespace {

template <class Message>
void write_event(lcm::LogFile& log, int64_t utime, const std::string& channel, const Message& m) {
  std::string buf(static_cast<size_t>(m.getEncodedSize()), '\0');
  m.encode(&buf[0], 0, static_cast<int>(buf.size()));
  lcm::LogEvent e;
  e.eventnum = 0;  // numbered by the log
  e.timestamp = utime;
  e.channel = channel;
  e.datalen = static_cast<int32_t>(buf.size());
  e.data = &buf[0];
  if (log.writeEvent(&e) != 0) throw std::runtime_error("cannot write the LCM log");
}

int usage() {
  std::fprintf(stderr, "usage: carmen2lcm LOG.clf[.gz] OUT.lcmlog [--laser-channel LIDAR] [--odom-channel POSE]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) return usage();
  std::string laser_channel = "LIDAR", odom_channel = "POSE";
  for (int i = 3; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--laser-channel")) laser_channel = argv[i + 1];
    else if (!std::strcmp(argv[i], "--odom-channel")) odom_channel = argv[i + 1];
    else return usage();
  }
  try {
    rbpf::CarmenReader reader(argv[1]);
    lcm::LogFile log(argv[2], "w");
    if (!log.good()) throw std::runtime_error(std::string("cannot create ") + argv[2]);
    rbpf::LaserScan scan;
    size_t n = 0;
    while (reader.next_scan(scan)) {
      const rbpf::Pose2& o = scan.laser_offset;
      if (o.x != 0.0 || o.y != 0.0 || o.theta != 0.0)
        throw std::runtime_error("scan " + std::to_string(n + 1) + " has a laser offset from the robot");
      const int64_t utime = rbpf::utime_of(scan.timestamp_s);
      bot_core::pose_t pose{};
      pose.utime = utime;
      pose.pos[0] = scan.odometry.x;
      pose.pos[1] = scan.odometry.y;
      pose.orientation[0] = std::cos(scan.odometry.theta / 2.0);
      pose.orientation[3] = std::sin(scan.odometry.theta / 2.0);
      write_event(log, utime, odom_channel, pose);
      bot_core::planar_lidar_t laser;
      laser.utime = utime;
      laser.nranges = static_cast<int32_t>(scan.ranges_m.size());
      laser.ranges = scan.ranges_m;
      laser.nintensities = 0;
      laser.rad0 = static_cast<float>(scan.start_angle_rad);
      laser.radstep = static_cast<float>(scan.angle_increment_rad);
      write_event(log, utime, laser_channel, laser);
      ++n;
    }
    if (!reader.stats().stream_error.empty())
      std::fprintf(stderr, "carmen2lcm: warning: %s\n", reader.stats().stream_error.c_str());
    std::printf("carmen2lcm: %zu scans -> %s (%s + %s), %zu malformed lines skipped\n", n, argv[2],
                laser_channel.c_str(), odom_channel.c_str(), reader.stats().malformed);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "carmen2lcm: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
