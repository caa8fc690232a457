// CARMEN line parser. Tokens are string_views into the line (no copies, no
// iostreams); numbers are converted strictly, see text_fields.h.
#include "io/log/carmen_parser.h"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "io/log/text_fields.h"

namespace rbpf {

namespace {

using io_detail::NumStatus;
using io_detail::parse_number;
using io_detail::quote;

// Beyond this a "number of readings" field is treated as corrupt, not as data.
constexpr long long kMaxReadings = 1000000;

// Reads the fields of one record and describes the first problem found.
// Field numbers count from 1 after the record type, as in the CARMEN docs.
class Record {
 public:
  Record(const char* type, const std::vector<std::string_view>& tokens)
      : type_(type), tok_(tokens) {}

  size_t fields() const { return tok_.size() - 1; }
  const std::string& error() const { return error_; }

  // Field `i` as a double; `finite` rejects nan/inf (poses, timestamps, angles).
  bool real(size_t i, const char* name, bool finite, double& out) {
    const NumStatus st = parse_number(tok_[i], out);
    if (st != NumStatus::Ok) return fail(i, name, io_detail::describe(st));
    if (finite && !std::isfinite(out)) return fail(i, name, "is not finite");
    return true;
  }

  // Field `i` as an integer (type codes, counts).
  bool integer(size_t i, const char* name, long long& out) {
    const NumStatus st = parse_number(tok_[i], out);
    if (st != NumStatus::Ok) return fail(i, name, st == NumStatus::OutOfRange ? "is out of range" : "is not an integer");
    return true;
  }

  // A reading count in field `i`: 1..kMaxReadings (or 0.. with allow_zero).
  bool count(size_t i, const char* name, bool allow_zero, long long& out) {
    if (!integer(i, name, out)) return false;
    if (out < 0 || (out == 0 && !allow_zero)) return fail(i, name, allow_zero ? "is negative" : "must be positive");
    if (out > kMaxReadings) return fail(i, name, "exceeds the limit of 1000000 readings");
    return true;
  }

  // `n` readings starting at field `first` into `out` (nan/inf/negative kept).
  bool readings(size_t first, long long n, const char* what, std::vector<float>& out) {
    out.resize(static_cast<size_t>(n));
    for (size_t k = 0; k < out.size(); ++k) {
      const NumStatus st = parse_number(tok_[first + k], out[k]);
      if (st != NumStatus::Ok) {
        const std::string name = std::string(what) + " " + std::to_string(k + 1) + " of " + std::to_string(n);
        return fail(first + k, name.c_str(), io_detail::describe(st));
      }
    }
    return true;
  }

  bool fail(const std::string& message) {
    error_ = std::string(type_) + ": " + message;
    return false;
  }

  bool fail(size_t i, const char* name, const char* problem) {
    return fail("field " + std::to_string(i) + " (" + name + ") " + quote(tok_[i]) + " " + problem);
  }

  // Exact field count check with an "expected vs got" message.
  bool expect_fields(size_t expected, const char* layout) {
    if (fields() == expected) return true;
    return fail("expected " + std::to_string(expected) + " fields (" + layout + "), got " +
                std::to_string(fields()));
  }

 private:
  const char* type_;
  const std::vector<std::string_view>& tok_;
  std::string error_;
};

CarmenLine malformed(const Record& r) { return {CarmenLineKind::Malformed, r.error()}; }

// Beam angles are kept at the precision of the ranges (float), the precision
// LCM's planar_lidar_t carries them in: a scan read from a log and the same
// scan received over LCM are then the same scan, bit for bit.
double sensor_precision(double angle_rad) { return static_cast<double>(static_cast<float>(angle_rad)); }

Pose2 make_pose(double x, double y, double theta) { return {x, y, normalize_angle(theta)}; }

// Reads "x y theta" at fields first..first+2 with the given names.
bool read_pose(Record& r, size_t first, const char* const names[3], Pose2& out) {
  double x = 0, y = 0, t = 0;
  if (!r.real(first, names[0], true, x) || !r.real(first + 1, names[1], true, y) ||
      !r.real(first + 2, names[2], true, t))
    return false;
  out = make_pose(x, y, t);
  return true;
}

// The laser pose in the robot frame. Finite poses far enough apart (1e308 and
// -1e308) give an infinite offset, which the filter would silently drop.
bool laser_offset(Record& r, const Pose2& robot, const Pose2& laser, const char* robot_name, Pose2& out) {
  out = between(robot, laser);
  if (std::isfinite(out.x) && std::isfinite(out.y) && std::isfinite(out.theta)) return true;
  return r.fail(std::string("laser pose and ") + robot_name + " pose are too far apart (offset is not finite)");
}

// A scan outside the filter's limits (scan_input_problem) is a malformed
// line here, so the user learns which line it is.
bool within_limits(Record& r, double timestamp_s, const Pose2& robot, const Pose2& offset,
                   double start, double increment, size_t beams) {
  const char* problem = scan_input_problem(timestamp_s, robot, offset, start, increment, beams);
  return problem == nullptr || r.fail(problem);
}

thread_local std::vector<float> t_ranges;      // scratch: scan stays untouched on error
thread_local std::vector<float> t_remissions;

// FLASER n r1..rn x y theta odom_x odom_y odom_theta ipc_ts host logger_ts
CarmenLine parse_flaser(const std::vector<std::string_view>& tok, LaserScan& scan) {
  Record r("FLASER", tok);
  if (r.fields() < 1) {
    r.fail("missing field 1 (num_readings)");
    return malformed(r);
  }
  long long n = 0;
  if (!r.count(1, "num_readings", false, n)) return malformed(r);
  const size_t expected = static_cast<size_t>(n) + 10;
  if (r.fields() < expected) {
    if (r.fields() - 1 < static_cast<size_t>(n))
      r.fail("declares " + std::to_string(n) + " ranges but line has only " + std::to_string(r.fields()) + " fields");
    else
      r.fail("declares " + std::to_string(n) + " ranges, so expects " + std::to_string(expected) +
             " fields, but line has only " + std::to_string(r.fields()));
    return malformed(r);
  }
  if (!r.expect_fields(expected, "num_readings, ranges, laser pose, odom pose, ipc_timestamp, "
                                 "ipc_hostname, logger_timestamp"))
    return malformed(r);
  if (!r.readings(2, n, "range", t_ranges)) return malformed(r);
  const size_t b = static_cast<size_t>(n) + 2;
  static const char* const kLaser[3] = {"laser_x", "laser_y", "laser_theta"};
  static const char* const kOdom[3] = {"odom_x", "odom_y", "odom_theta"};
  Pose2 laser, odom;
  double ipc_ts = 0, logger_ts = 0;
  if (!read_pose(r, b, kLaser, laser) || !read_pose(r, b + 3, kOdom, odom) ||
      !r.real(b + 6, "ipc_timestamp", true, ipc_ts) || !r.real(b + 8, "logger_timestamp", true, logger_ts))
    return malformed(r);
  Pose2 offset;
  if (!laser_offset(r, odom, laser, "odom", offset)) return malformed(r);
  // No field of view in FLASER: 180 degrees from -90 by CARMEN convention.
  const double start = sensor_precision(-kPi / 2.0);
  const double increment = sensor_precision(
      (n % 2 == 1 && n > 1) ? kPi / static_cast<double>(n - 1) : kPi / static_cast<double>(n));
  if (!within_limits(r, ipc_ts, odom, offset, start, increment, static_cast<size_t>(n)))
    return malformed(r);

  scan.timestamp_s = ipc_ts;
  scan.odometry = odom;
  scan.laser_offset = offset;
  scan.start_angle_rad = start;
  scan.angle_increment_rad = increment;
  scan.ranges_m.assign(t_ranges.begin(), t_ranges.end());
  return {CarmenLineKind::Laser, {}};
}

// ROBOTLASER1 laser_type start_angle field_of_view angular_resolution
//   maximum_range accuracy remission_mode num_readings [ranges]
//   num_remissions [remissions] laser_x laser_y laser_theta robot_x robot_y
//   robot_theta laser_tv laser_rv forward_safety_dist side_safety_dist
//   turn_axis ipc_timestamp ipc_hostname logger_timestamp
CarmenLine parse_robotlaser1(const std::vector<std::string_view>& tok, LaserScan& scan) {
  Record r("ROBOTLASER1", tok);
  constexpr size_t kFixedFields = 23;  // all fields but the ranges and remissions
  if (r.fields() < 8) {
    r.fail("expected at least " + std::to_string(kFixedFields + 1) + " fields, got " + std::to_string(r.fields()));
    return malformed(r);
  }
  long long n = 0, m = 0;
  if (!r.count(8, "num_readings", false, n)) return malformed(r);
  const size_t un = static_cast<size_t>(n);
  if (r.fields() < un + 9) {
    r.fail("declares " + std::to_string(n) + " ranges but line has only " + std::to_string(r.fields()) + " fields");
    return malformed(r);
  }
  if (!r.count(un + 9, "num_remissions", true, m)) return malformed(r);
  const size_t um = static_cast<size_t>(m);
  if (r.fields() < un + 9 + um) {
    r.fail("declares " + std::to_string(m) + " remissions but line has only " + std::to_string(r.fields()) + " fields");
    return malformed(r);
  }
  if (!r.expect_fields(kFixedFields + un + um, "header, ranges, remissions, laser pose, robot pose, "
                                              "velocities, safety distances, turn_axis, timestamps, host"))
    return malformed(r);

  long long laser_type = 0, remission_mode = 0;
  double start = 0, fov = 0, resolution = 0, max_range = 0, accuracy = 0;
  if (!r.integer(1, "laser_type", laser_type) || !r.real(2, "start_angle", true, start) ||
      !r.real(3, "field_of_view", true, fov) || !r.real(4, "angular_resolution", true, resolution) ||
      !r.real(5, "maximum_range", false, max_range) || !r.real(6, "accuracy", false, accuracy) ||
      !r.integer(7, "remission_mode", remission_mode))
    return malformed(r);
  // The angles are kept as float (sensor_precision): a double beyond float's range does not fit.
  constexpr double kFloatMax = std::numeric_limits<float>::max();
  if (std::fabs(start) > kFloatMax) {
    r.fail(2, "start_angle", "is out of range");
    return malformed(r);
  }
  if (std::fabs(resolution) > kFloatMax) {
    r.fail(4, "angular_resolution", "is out of range");
    return malformed(r);
  }
  if (!r.readings(9, n, "range", t_ranges) || !r.readings(un + 10, m, "remission", t_remissions))
    return malformed(r);
  const size_t b = un + um + 10;
  static const char* const kLaser[3] = {"laser_x", "laser_y", "laser_theta"};
  static const char* const kRobot[3] = {"robot_x", "robot_y", "robot_theta"};
  static const char* const kRest[5] = {"laser_tv", "laser_rv", "forward_safety_dist", "side_safety_dist", "turn_axis"};
  Pose2 laser, robot;
  if (!read_pose(r, b, kLaser, laser) || !read_pose(r, b + 3, kRobot, robot)) return malformed(r);
  double unused = 0;
  for (size_t k = 0; k < 5; ++k)
    if (!r.real(b + 6 + k, kRest[k], false, unused)) return malformed(r);
  double ipc_ts = 0, logger_ts = 0;
  if (!r.real(b + 11, "ipc_timestamp", true, ipc_ts) || !r.real(b + 13, "logger_timestamp", true, logger_ts))
    return malformed(r);
  Pose2 offset;
  if (!laser_offset(r, robot, laser, "robot", offset)) return malformed(r);
  if (!within_limits(r, ipc_ts, robot, offset, sensor_precision(start),
                     sensor_precision(resolution), un))
    return malformed(r);

  scan.timestamp_s = ipc_ts;
  scan.odometry = robot;
  scan.laser_offset = offset;
  scan.start_angle_rad = sensor_precision(start);
  scan.angle_increment_rad = sensor_precision(resolution);
  scan.ranges_m.assign(t_ranges.begin(), t_ranges.end());
  return {CarmenLineKind::Laser, {}};
}

// ODOM x y theta tv rv accel ipc_timestamp ipc_hostname logger_timestamp
CarmenLine parse_odom(const std::vector<std::string_view>& tok, OdometryRecord& odom) {
  Record r("ODOM", tok);
  if (!r.expect_fields(9, "x y theta tv rv accel ipc_timestamp ipc_hostname logger_timestamp"))
    return malformed(r);
  static const char* const kPose[3] = {"x", "y", "theta"};
  Pose2 pose;
  double tv = 0, rv = 0, accel = 0, ipc_ts = 0, logger_ts = 0;
  if (!read_pose(r, 1, kPose, pose) || !r.real(4, "tv", false, tv) || !r.real(5, "rv", false, rv) ||
      !r.real(6, "accel", false, accel) || !r.real(7, "ipc_timestamp", true, ipc_ts) ||
      !r.real(9, "logger_timestamp", true, logger_ts))
    return malformed(r);
  odom.timestamp_s = ipc_ts;
  odom.pose = pose;
  odom.tv_mps = tv;
  odom.rv_radps = rv;
  return {CarmenLineKind::Odometry, {}};
}

}  // namespace

CarmenLine parse_carmen_line(std::string_view line, LaserScan& scan, OdometryRecord& odom) {
  thread_local std::vector<std::string_view> tokens;
  io_detail::split_fields(line, tokens);
  if (tokens.empty() || tokens[0].front() == '#') return {CarmenLineKind::Ignored, {}};
  const std::string_view type = tokens[0];
  if (type == "FLASER") return parse_flaser(tokens, scan);
  if (type == "ROBOTLASER1") return parse_robotlaser1(tokens, scan);
  if (type == "ODOM") return parse_odom(tokens, odom);
  return {CarmenLineKind::Ignored, {}};
}

}  // namespace rbpf
