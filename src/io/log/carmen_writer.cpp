// CARMEN line formatting with snprintf (needs the "C" numeric locale, the
// default unless the program calls setlocale), numbers as in the benchmark logs.
#include "io/log/carmen_writer.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "io/file_output.h"

namespace rbpf {

namespace {

// Poses and times must be finite: the parser rejects anything else.
void append_finite(std::string& out, double v, const char* what) {
  if (!std::isfinite(v)) throw std::invalid_argument(std::string("CARMEN writer: ") + what + " is not finite");
  out += ' ';
  io_detail::append_format(out, "%.6f", v);
}

// Beam angles with 9 decimals: 6 would put the last of 1000 beams 1e-4 rad off.
void append_angle(std::string& out, double v, const char* what) {
  if (!std::isfinite(v)) throw std::invalid_argument(std::string("CARMEN writer: ") + what + " is not finite");
  out += ' ';
  io_detail::append_format(out, "%.9f", v);
}

void append_pose(std::string& out, const Pose2& p, const char* what) {
  append_finite(out, p.x, what);
  append_finite(out, p.y, what);
  append_finite(out, p.theta, what);
}

void check_host(const std::string& host) {
  if (host.empty()) throw std::invalid_argument("CARMEN writer: empty host name");
  for (char c : host)
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\v' || c == '\f')
      throw std::invalid_argument("CARMEN writer: host name '" + host + "' contains white space");
}

void append_times(std::string& out, double timestamp_s, const std::string& host) {
  append_finite(out, timestamp_s, "timestamp");
  out += ' ';
  out += host;
  append_finite(out, timestamp_s, "timestamp");  // logger_timestamp: same as ipc
}

}  // namespace

std::string format_flaser_line(const LaserScan& scan, const std::string& host) {
  const size_t n = scan.ranges_m.size();
  if (n == 0) throw std::invalid_argument("format_flaser_line: scan has no ranges");
  // The parser's 180-degree convention; anything else would be read back wrong.
  const double expected_inc = (n % 2 == 1 && n > 1) ? kPi / static_cast<double>(n - 1) : kPi / static_cast<double>(n);
  constexpr double kTolRad = 1e-6;  // the parser keeps angles at float precision
  if (!(std::fabs(scan.start_angle_rad + kPi / 2.0) <= kTolRad) ||
      !(std::fabs(scan.angle_increment_rad - expected_inc) <= kTolRad))
    throw std::invalid_argument("format_flaser_line: FLASER needs a 180 degree scan from -90 degrees, got start " +
                                std::to_string(scan.start_angle_rad) + " rad, increment " +
                                std::to_string(scan.angle_increment_rad) + " rad for " + std::to_string(n) +
                                " beams");
  check_host(host);

  std::string out;
  out.reserve(32 + n * 6);
  out += "FLASER ";
  out += std::to_string(n);
  for (float r : scan.ranges_m) {
    out += ' ';
    io_detail::append_format(out, "%.2f", static_cast<double>(r));
  }
  append_pose(out, compose(scan.odometry, scan.laser_offset), "laser pose");
  append_pose(out, scan.odometry, "odometry");
  append_times(out, scan.timestamp_s, host);
  return out;
}

std::string format_robotlaser1_line(const LaserScan& scan, double max_range_m, const std::string& host) {
  const size_t n = scan.ranges_m.size();
  if (n == 0) throw std::invalid_argument("format_robotlaser1_line: scan has no ranges");
  check_host(host);
  std::string out;
  out.reserve(96 + n * 6);
  out += "ROBOTLASER1 0";
  append_angle(out, scan.start_angle_rad, "start angle");
  append_angle(out, scan.angle_increment_rad * static_cast<double>(n - 1), "field of view");
  append_angle(out, scan.angle_increment_rad, "angular resolution");
  append_finite(out, max_range_m, "maximum range");
  out += " 0.01 0 ";  // accuracy, remission mode
  out += std::to_string(n);
  for (float r : scan.ranges_m) {
    out += ' ';
    io_detail::append_format(out, "%.2f", static_cast<double>(r));
  }
  out += " 0";  // no remissions
  append_pose(out, compose(scan.odometry, scan.laser_offset), "laser pose");
  append_pose(out, scan.odometry, "robot pose");
  out += " 0 0 0 0 0";  // laser tv, rv, safety distances, turn axis
  append_times(out, scan.timestamp_s, host);
  return out;
}

std::string format_odom_line(const OdometryRecord& odom, const std::string& host) {
  check_host(host);
  std::string out = "ODOM";
  append_pose(out, odom.pose, "odometry");
  append_finite(out, odom.tv_mps, "tv");
  append_finite(out, odom.rv_radps, "rv");
  append_finite(out, 0.0, "accel");  // not modelled; written as 0 like the benchmark logs
  append_times(out, odom.timestamp_s, host);
  return out;
}

}  // namespace rbpf
