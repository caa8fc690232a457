// carmen2lcm LOG OUT.lcmlog: a CARMEN log as an LCM log of laser
// (bot_core.planar_lidar_t on LIDAR) and odometry (bot_core.pose_t on POSE),
// for `lcm-logplayer OUT.lcmlog` into `rbpf-slam live`.
//
// --odometry-source scan (the default): every scan becomes a pose_t with the
// scan's own odometry followed by the planar_lidar_t, both stamped with the
// scan's time, so `live` pairs them exactly as `map` reads them from the
// CARMEN line. --odometry-source odom: the log's ODOM lines become their own
// pose_t stream, stamped with their times, and the laser carries no odometry,
// as on a robot (live then interpolates the odometry at each scan's time; the
// benchmark logs' ODOM times are message arrival times, the simulator's
// `--odom-rate` writes exact ones). Events are written in the log's order.
// Scans are read by the same CarmenReader as `rbpf-slam map`; a scan whose
// laser is offset from the robot is refused (live takes one fixed --laser-offset).
#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>

#include <lcm/lcm-cpp.hpp>

#include "bot_core/planar_lidar_t.hpp"
#include "bot_core/pose_t.hpp"
#include "io/log/carmen_reader.h"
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

bot_core::pose_t pose_message(double time_s, const rbpf::Pose2& p) {
  bot_core::pose_t pose{};
  pose.utime = rbpf::utime_of(time_s);
  pose.pos[0] = p.x;
  pose.pos[1] = p.y;
  pose.orientation[0] = std::cos(p.theta / 2.0);
  pose.orientation[3] = std::sin(p.theta / 2.0);
  return pose;
}

int usage() {
  std::fprintf(stderr,
               "usage: carmen2lcm LOG.clf[.gz] OUT.lcmlog [--laser-channel LIDAR] [--odom-channel POSE] "
               "[--odometry-source scan|odom]\n");
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) return usage();
  std::string laser_channel = "LIDAR", odom_channel = "POSE", odometry_source = "scan";
  if (argc % 2 == 0) return usage();  // every option takes a value
  for (int i = 3; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--laser-channel")) laser_channel = argv[i + 1];
    else if (!std::strcmp(argv[i], "--odom-channel")) odom_channel = argv[i + 1];
    else if (!std::strcmp(argv[i], "--odometry-source")) odometry_source = argv[i + 1];
    else return usage();
  }
  if (odometry_source != "scan" && odometry_source != "odom") return usage();
  const bool odom_stream = odometry_source == "odom";
  try {
    lcm::LogFile log(argv[2], "w");
    if (!log.good()) throw std::runtime_error(std::string("cannot create ") + argv[2]);
    size_t odometry_messages = 0;
    rbpf::CarmenReaderOptions options;
    if (odom_stream)
      options.on_odometry = [&](const rbpf::OdometryRecord& r) {
        write_event(log, rbpf::utime_of(r.timestamp_s), odom_channel, pose_message(r.timestamp_s, r.pose));
        ++odometry_messages;
      };
    rbpf::CarmenReader reader(argv[1], options);
    rbpf::LaserScan scan;
    size_t n = 0;
    while (reader.next_scan(scan)) {
      const rbpf::Pose2& o = scan.laser_offset;
      if (o.x != 0.0 || o.y != 0.0 || o.theta != 0.0)
        throw std::runtime_error("scan " + std::to_string(n + 1) + " has a laser offset from the robot");
      const int64_t utime = rbpf::utime_of(scan.timestamp_s);
      if (!odom_stream) {
        write_event(log, utime, odom_channel, pose_message(scan.timestamp_s, scan.odometry));
        ++odometry_messages;
      }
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
    std::printf("carmen2lcm: %zu scans, %zu odometry messages (from the %s) -> %s (%s + %s), %zu malformed lines skipped\n",
                n, odometry_messages, odom_stream ? "ODOM lines" : "scans", argv[2], laser_channel.c_str(),
                odom_channel.c_str(), reader.stats().malformed);
    if (odom_stream && odometry_messages == 0)
      throw std::runtime_error(std::string(argv[1]) + " has no ODOM lines for --odometry-source odom");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "carmen2lcm: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
