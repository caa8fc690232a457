// Parsing of single CARMEN log lines (FLASER, ROBOTLASER1, ODOM).
//
// Contract: parse_carmen_line never throws and never crashes on any input;
// a line it cannot use is reported as Malformed with a message that names the
// field that is wrong. Lines of other CARMEN message types, comments ('#')
// and blank lines are Ignored.
//
// FLASER has no field-of-view field: by CARMEN convention the front laser
// covers 180 degrees starting at -90 degrees; n readings with n even are
// spaced 180/n degrees, n odd are spaced 180/(n-1) degrees (so 180 -> 1 deg,
// 360 and 361 -> 0.5 deg). ROBOTLASER1 carries start angle and resolution.
// The scan's odometry is the robot (odom) pose triple; laser_offset is the
// laser pose expressed in the robot frame.
#pragma once

#include <string>
#include <string_view>

#include "core/common/laser_scan.h"

namespace rbpf {

struct OdometryRecord {
  double timestamp_s = 0.0;
  Pose2 pose;
  double tv_mps = 0.0;
  double rv_radps = 0.0;
};

enum class CarmenLineKind { Laser, Odometry, Ignored, Malformed };

struct CarmenLine {
  CarmenLineKind kind = CarmenLineKind::Ignored;
  std::string error;  // set when kind == Malformed, e.g. "FLASER: range 17 is not a number"
};

// Parses one line (without its terminator). On Laser fills `scan`, on
// Odometry fills `odom`; the other output is left untouched.
CarmenLine parse_carmen_line(std::string_view line, LaserScan& scan, OdometryRecord& odom);

}  // namespace rbpf
