// parse_carmen_line (FLASER, ROBOTLASER1, ODOM) and the CARMEN writer.
#include "io/log/carmen_parser.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/log/carmen_writer.h"

namespace rbpf {
namespace {

struct Parsed {
  CarmenLine line;
  LaserScan scan;
  OdometryRecord odom;
};

Parsed parse(std::string_view text) {
  Parsed p;
  p.line = parse_carmen_line(text, p.scan, p.odom);
  return p;
}

// Asserts the line is Malformed and its message contains `needle`.
void expect_malformed(const std::string& text, const std::string& needle) {
  const Parsed p = parse(text);
  EXPECT_EQ(p.line.kind, CarmenLineKind::Malformed) << text;
  EXPECT_NE(p.line.error.find(needle), std::string::npos) << "message: " << p.line.error << "\nline: " << text;
}

// n ranges "1.00 1.01 ..." as text.
std::string ranges_text(int n) {
  std::string s;
  for (int i = 0; i < n; ++i) s += " " + std::to_string(100 + i).insert(1, ".");
  return s;
}

// A valid FLASER line with n beams; laser and odometry pose (1, 2, 0.5).
std::string flaser(int n) {
  return "FLASER " + std::to_string(n) + ranges_text(n) + " 1 2 0.5 1 2 0.5 100.25 host 100.5";
}

// Beam angles come out at float precision (see carmen_parser.cpp).
double f32(double a) { return static_cast<double>(static_cast<float>(a)); }

const std::string kOdom = "ODOM 1.5 -2.25 0.75 0.3 -0.1 0.0 1234.5 nohost 1234.75";

// --- FLASER -----------------------------------------------------------------

TEST(CarmenParser, FlaserFieldsByHand) {
  // Odometry (1, 2, pi/2); laser pose (1, 2.2, pi/2) is 0.2 m ahead of the robot.
  const Parsed p = parse("FLASER 4 1.5 nan -1 inf 1 2.2 1.5707963267948966 1 2 1.5707963267948966 "
                         "100.25 myhost 100.5");
  ASSERT_EQ(p.line.kind, CarmenLineKind::Laser) << p.line.error;
  EXPECT_TRUE(p.line.error.empty());
  EXPECT_DOUBLE_EQ(p.scan.timestamp_s, 100.25);  // ipc_timestamp, not logger
  EXPECT_DOUBLE_EQ(p.scan.odometry.x, 1.0);
  EXPECT_DOUBLE_EQ(p.scan.odometry.y, 2.0);
  EXPECT_DOUBLE_EQ(p.scan.odometry.theta, kPi / 2);
  EXPECT_NEAR(p.scan.laser_offset.x, 0.2, 1e-12);
  EXPECT_NEAR(p.scan.laser_offset.y, 0.0, 1e-12);
  EXPECT_NEAR(p.scan.laser_offset.theta, 0.0, 1e-12);
  EXPECT_EQ(p.scan.start_angle_rad, f32(-kPi / 2));
  EXPECT_EQ(p.scan.angle_increment_rad, f32(kPi / 4));
  ASSERT_EQ(p.scan.ranges_m.size(), 4u);
  EXPECT_EQ(p.scan.ranges_m[0], 1.5f);
  EXPECT_TRUE(std::isnan(p.scan.ranges_m[1]));  // raw readings are kept as they are
  EXPECT_EQ(p.scan.ranges_m[2], -1.0f);
  EXPECT_TRUE(std::isinf(p.scan.ranges_m[3]));
}

TEST(CarmenParser, FlaserEqualPosesGiveZeroOffset) {
  const Parsed p = parse(flaser(180));
  ASSERT_EQ(p.line.kind, CarmenLineKind::Laser) << p.line.error;
  EXPECT_EQ(p.scan.laser_offset.x, 0.0);
  EXPECT_EQ(p.scan.laser_offset.y, 0.0);
  EXPECT_EQ(p.scan.laser_offset.theta, 0.0);
  EXPECT_EQ(p.scan.ranges_m.size(), 180u);
  EXPECT_EQ(p.scan.ranges_m[179], 2.79f);
}

TEST(CarmenParser, FlaserAngleConvention) {
  // 180 degrees from -90: n even -> pi/n, n odd -> pi/(n-1), n = 1 -> pi.
  const std::vector<std::pair<int, double>> cases = {
      {180, kPi / 180}, {181, kPi / 180}, {360, kPi / 360}, {361, kPi / 360}, {4, kPi / 4}, {5, kPi / 4}, {1, kPi}};
  for (const auto& [n, inc] : cases) {
    const Parsed p = parse(flaser(n));
    ASSERT_EQ(p.line.kind, CarmenLineKind::Laser) << n << ": " << p.line.error;
    EXPECT_EQ(p.scan.angle_increment_rad, f32(inc)) << n;
    EXPECT_EQ(p.scan.start_angle_rad, f32(-kPi / 2)) << n;
    EXPECT_EQ(p.scan.ranges_m.size(), static_cast<size_t>(n));
  }
}

TEST(CarmenParser, WhiteSpaceIsFlexible) {
  const Parsed p = parse("  FLASER\t2  1.0\t\t2.0 0 0 0 0 0 0 5.5 h 5.5  \r");
  ASSERT_EQ(p.line.kind, CarmenLineKind::Laser) << p.line.error;
  EXPECT_EQ(p.scan.ranges_m, (std::vector<float>{1.0f, 2.0f}));
  EXPECT_DOUBLE_EQ(p.scan.timestamp_s, 5.5);
}

TEST(CarmenParser, ThetaIsNormalised) {
  const Parsed p = parse("ODOM 0 0 4.0 0 0 0 1 h 1");
  ASSERT_EQ(p.line.kind, CarmenLineKind::Odometry) << p.line.error;
  EXPECT_NEAR(p.odom.pose.theta, 4.0 - 2 * kPi, 1e-12);
}

TEST(CarmenParser, FlaserBadCounts) {
  expect_malformed("FLASER", "FLASER: missing field 1 (num_readings)");
  expect_malformed("FLASER 0 1 2 0.5 1 2 0.5 100.25 host 100.5", "FLASER: field 1 (num_readings) '0' must be positive");
  expect_malformed("FLASER -3 1 2 3 1 2 0.5 1 2 0.5 100.25 host 100.5", "field 1 (num_readings) '-3' must be positive");
  expect_malformed("FLASER 2000000 1 2", "field 1 (num_readings) '2000000' exceeds the limit of 1000000 readings");
  expect_malformed("FLASER 99999999999999999999999 1 2", "field 1 (num_readings) '99999999999999999999999' is out of range");
  expect_malformed("FLASER 4.5 1 2 3 4 1 2 0.5 1 2 0.5 100.25 host 100.5", "'4.5' is not an integer");
  expect_malformed("FLASER abc 1 2", "field 1 (num_readings) 'abc' is not an integer");
  // 180 declared, 94 fields after the count: 95 fields in all.
  expect_malformed("FLASER 180" + ranges_text(94), "FLASER: declares 180 ranges but line has only 95 fields");
  // All ranges there, a trailing field missing.
  expect_malformed("FLASER 4" + ranges_text(4) + " 1 2 0.5 1 2 0.5 100.25 host",
                   "FLASER: declares 4 ranges, so expects 14 fields, but line has only 13");
  // One field too many is malformed too.
  const std::string extra = flaser(4) + " 7";
  expect_malformed(extra, "FLASER: expected 14 fields (");
  expect_malformed(extra, "got 15");
}

TEST(CarmenParser, FlaserBadNumbers) {
  expect_malformed("FLASER 4 1.0 abc 1.0 1.0 1 2 0.5 1 2 0.5 100.25 host 100.5",
                   "FLASER: field 3 (range 2 of 4) 'abc' is not a number");
  expect_malformed("FLASER 4 1.0 1.2.3 1.0 1.0 1 2 0.5 1 2 0.5 100.25 host 100.5", "'1.2.3' is not a number");
  expect_malformed("FLASER 4 1.0 12abc 1.0 1.0 1 2 0.5 1 2 0.5 100.25 host 100.5", "'12abc' is not a number");
  expect_malformed("FLASER 4 1.0 0x10 1.0 1.0 1 2 0.5 1 2 0.5 100.25 host 100.5", "'0x10' is not a number");
  expect_malformed("FLASER 4 1.0 1e99 1.0 1.0 1 2 0.5 1 2 0.5 100.25 host 100.5", "'1e99' is out of range");
  expect_malformed("FLASER 4 1 1 1 1 nan 2 0.5 1 2 0.5 100.25 host 100.5",
                   "FLASER: field 6 (laser_x) 'nan' is not finite");
  expect_malformed("FLASER 4 1 1 1 1 1 2 0.5 1 2 inf 100.25 host 100.5",
                   "FLASER: field 11 (odom_theta) 'inf' is not finite");
  expect_malformed("FLASER 4 1 1 1 1 1 2 0.5 1 2 0.5 -inf host 100.5",
                   "FLASER: field 12 (ipc_timestamp) '-inf' is not finite");
  expect_malformed("FLASER 4 1 1 1 1 1 2 0.5 1 2 0.5 100.25 host x",
                   "FLASER: field 14 (logger_timestamp) 'x' is not a number");
  expect_malformed("FLASER 4 1 1 1 1 1 y 0.5 1 2 0.5 100.25 host 100", "field 7 (laser_y) 'y' is not a number");
}

TEST(CarmenParser, SignsAndExponentsAreNumbers) {
  const Parsed p = parse("FLASER 2 +1.5 -2e-1 -1 2 0.5 1 2 0.5 1.0e2 host 1E2");
  ASSERT_EQ(p.line.kind, CarmenLineKind::Laser) << p.line.error;
  EXPECT_EQ(p.scan.ranges_m, (std::vector<float>{1.5f, -0.2f}));
  EXPECT_DOUBLE_EQ(p.scan.timestamp_s, 100.0);
  expect_malformed("FLASER 2 +-1 1 1 2 0.5 1 2 0.5 100.25 host 100.5", "'+-1' is not a number");
  expect_malformed("FLASER 2 + 1 1 2 0.5 1 2 0.5 100.25 host 100.5", "'+' is not a number");
}

TEST(CarmenParser, EveryTruncationOfAValidLineIsMalformed) {
  const std::string line = flaser(180);
  const size_t last_field = line.rfind(' ') + 1;
  for (size_t len = 0; len < last_field; ++len) {
    const Parsed p = parse(std::string_view(line).substr(0, len));
    if (len < 6) {  // "", "F" ... "FLASE" are no FLASER
      EXPECT_EQ(p.line.kind, CarmenLineKind::Ignored) << len;
    } else {
      ASSERT_EQ(p.line.kind, CarmenLineKind::Malformed) << "prefix of " << len << " chars";
      EXPECT_EQ(p.line.error.rfind("FLASER: ", 0), 0u) << p.line.error;
    }
  }
}

TEST(CarmenParser, ViewEndIsRespected) {
  // The view stops inside the buffer: the parser must not read "789" beyond it.
  const std::string buffer = "ODOM 1 2 0.5 0 0 0 5 h 6789";
  const Parsed p = parse(std::string_view(buffer).substr(0, buffer.size() - 3));
  ASSERT_EQ(p.line.kind, CarmenLineKind::Odometry) << p.line.error;
  EXPECT_DOUBLE_EQ(p.odom.timestamp_s, 5.0);
  const Parsed q = parse(std::string_view(buffer).substr(0, 20));  // "ODOM 1 2 0.5 0 0 0 5"
  EXPECT_EQ(q.line.kind, CarmenLineKind::Malformed);
}

// --- ROBOTLASER1 --------------------------------------------------------------

TEST(CarmenParser, RobotLaser1FieldsByHand) {
  // 3 ranges from -1.0 rad in 0.5 rad steps, 2 remissions; robot (1, 1, pi/2),
  // laser (1, 1.5, pi/2): the laser is 0.5 m ahead of the robot.
  const Parsed p = parse(
      "ROBOTLASER1 0 -1.0 1.0 0.5 80.0 0.01 0 3 1.25 nan 3.5 2 0.1 0.2 "
      "1 1.5 1.5707963267948966 1 1 1.5707963267948966 0.3 0.1 0.5 0.2 0.0 77.125 host 77.5");
  ASSERT_EQ(p.line.kind, CarmenLineKind::Laser) << p.line.error;
  EXPECT_DOUBLE_EQ(p.scan.timestamp_s, 77.125);
  EXPECT_DOUBLE_EQ(p.scan.start_angle_rad, -1.0);
  EXPECT_DOUBLE_EQ(p.scan.angle_increment_rad, 0.5);
  ASSERT_EQ(p.scan.ranges_m.size(), 3u);
  EXPECT_EQ(p.scan.ranges_m[0], 1.25f);
  EXPECT_TRUE(std::isnan(p.scan.ranges_m[1]));
  EXPECT_EQ(p.scan.ranges_m[2], 3.5f);
  EXPECT_DOUBLE_EQ(p.scan.odometry.x, 1.0);
  EXPECT_DOUBLE_EQ(p.scan.odometry.y, 1.0);
  EXPECT_DOUBLE_EQ(p.scan.odometry.theta, kPi / 2);
  EXPECT_NEAR(p.scan.laser_offset.x, 0.5, 1e-12);
  EXPECT_NEAR(p.scan.laser_offset.y, 0.0, 1e-12);
  EXPECT_NEAR(p.scan.laser_offset.theta, 0.0, 1e-12);
}

TEST(CarmenParser, RobotLaser1WithoutRemissions) {
  const Parsed p = parse("ROBOTLASER1 0 -1.5 3.0 1.5 80 0.01 0 2 1 2 0 0 0 0 0 0 0 0 0 0 0 0 9 h 9");
  ASSERT_EQ(p.line.kind, CarmenLineKind::Laser) << p.line.error;
  EXPECT_EQ(p.scan.ranges_m, (std::vector<float>{1.0f, 2.0f}));
}

TEST(CarmenParser, RobotLaser1Errors) {
  const std::string tail = " 0 0 0 0 0 0 0 0 0 0 0 9 h 9";  // 11 numbers + timestamps
  expect_malformed("ROBOTLASER1 0 -1.5 3.0", "ROBOTLASER1: expected at least 24 fields, got 3");
  expect_malformed("ROBOTLASER1 0 -1.5 3.0 1.5 80 0.01 0 0 0" + tail, "field 8 (num_readings) '0' must be positive");
  expect_malformed("ROBOTLASER1 0 -1.5 3.0 1.5 80 0.01 0 500 1 2 3", "declares 500 ranges but line has only 11 fields");
  expect_malformed("ROBOTLASER1 0 -1.5 3.0 1.5 80 0.01 0 2 1 2 -1" + tail, "field 11 (num_remissions) '-1' is negative");
  expect_malformed("ROBOTLASER1 0 -1.5 3.0 1.5 80 0.01 0 2 1 2 40" + tail, "declares 40 remissions but line has only");
  expect_malformed("ROBOTLASER1 0 -1.5 3.0 1.5 80 0.01 0 2 1 2 0" + tail + " extra", "expected 25 fields");
  expect_malformed("ROBOTLASER1 0 nan 3.0 1.5 80 0.01 0 2 1 2 0" + tail, "field 2 (start_angle) 'nan' is not finite");
  expect_malformed("ROBOTLASER1 x -1.5 3.0 1.5 80 0.01 0 2 1 2 0" + tail, "field 1 (laser_type) 'x' is not an integer");
  expect_malformed("ROBOTLASER1 0 -1.5 3.0 1.5 80 0.01 0 2 1 2 1 r" + tail, "field 12 (remission 1 of 1) 'r' is not a number");
  expect_malformed("ROBOTLASER1 0 -1.5 3.0 1.5 80 0.01 0 2 1 2 0 0 0 0 0 0 nan 0 0 0 0 0 9 h 9",
                   "field 17 (robot_theta) 'nan' is not finite");
  expect_malformed("ROBOTLASER1 0 -1.5 3.0 1.5 80 0.01 0 2 1 2 0 0 0 0 0 0 0 0 0 0 0 0 nan h 9",
                   "field 23 (ipc_timestamp) 'nan' is not finite");
}

// A line the parser accepts gives a scan the filter can use: finite numbers
// in, finite numbers out. Finite poses 2e308 apart overflowed the laser offset
// to inf, and a ROBOTLASER1 angle beyond float's range (angles are kept as
// float) became inf; the filter then dropped the scan without a message. Both
// are now Malformed, naming what is wrong (tests/fuzz/regressions/carmen_line/).
TEST(CarmenParser, ValuesThatOverflowTheScanAreMalformed) {
  expect_malformed("FLASER 1 0.5 1e308 0 0 -1e308 0 0 1 h 2",
                   "FLASER: laser pose and odom pose are too far apart (offset is not finite)");
  expect_malformed("ROBOTLASER1 0 -1.5 3.0 1.5 80 0.01 0 2 1 2 0 0 -1.7e308 0 0 1.7e308 0 0 0 0 0 0 9 h 9",
                   "ROBOTLASER1: laser pose and robot pose are too far apart");
  const std::string tail = " 0 0 0 0 0 0 0 0 0 0 0 9 h 9";
  expect_malformed("ROBOTLASER1 0 -1e39 3.0 1.5 80 0.01 0 2 1 2 0" + tail, "field 2 (start_angle) '-1e39' is out of range");
  expect_malformed("ROBOTLASER1 0 -1.5 3.0 1e300 80 0.01 0 2 1 2 0" + tail,
                   "field 4 (angular_resolution) '1e300' is out of range");
}

// A scan beyond the filter's limits (scan_input_problem) is Malformed here,
// naming the line: such values come from corrupt records, and mapped they
// overflowed the grid's cell indices or allocated an index over their extent.
TEST(CarmenParser, ScansBeyondTheFiltersLimitsAreMalformed) {
  expect_malformed("FLASER 1 0.5 1e300 0 0 1e300 0 0 1 h 2", "FLASER: odometry x or y is beyond 1e7 m");
  expect_malformed("FLASER 1 0.5 12 0 0 0 0 0 1 h 2",
                   "FLASER: laser is more than 10 m from the robot (laser pose against robot pose: not a mounting offset)");
  const std::string tail = " 0 0 0 0 0 0 0 0 0 0 0 9 h 9";
  expect_malformed("ROBOTLASER1 0 -3e38 3.0 1.5 80 0.01 0 2 1 2 0" + tail,
                   "ROBOTLASER1: start angle is beyond 2 pi");
  expect_malformed("ROBOTLASER1 0 -1.5 3.0 0 80 0.01 0 2 1 2 0" + tail, "ROBOTLASER1: angle increment is 0");
  expect_malformed("ROBOTLASER1 0 -1.5 3.0 1e30 80 0.01 0 2 1 2 0" + tail,
                   "ROBOTLASER1: beams span more than 4 pi (angle increment x (beam count - 1))");
  // At the limits the scan is still data: a 360-degree scanner whose first and
  // last beams both point backwards, a laser mounted 10 m away, a robot 1e7 m
  // out (UTM northings), a 721-beam 0.5-degree scan whose increment CARMEN
  // printed rounded up (0.008727: 720 x 0.008727 = 6.28344 > 2 pi).
  EXPECT_EQ(parse("ROBOTLASER1 0 -3.14159 6.28318 3.14159 80 0.01 0 3 1 2 3 0" + tail).line.kind,
            CarmenLineKind::Laser);
  EXPECT_EQ(parse("FLASER 1 0.5 10000010 5300000 0 1e7 5300000 0 1 h 2").line.kind, CarmenLineKind::Laser);
  std::string wide = "ROBOTLASER1 0 -3.141593 6.283185 0.008727 80 0.01 0 721";
  for (int i = 0; i < 721; ++i) wide += " 5";
  EXPECT_EQ(parse(wide + " 0" + tail).line.kind, CarmenLineKind::Laser);
  EXPECT_EQ(parse("ROBOTLASER1 0 -1.5 3.0 0 80 0.01 0 1 1 0" + tail).line.kind, CarmenLineKind::Laser);
}

// --- ODOM ---------------------------------------------------------------------

TEST(CarmenParser, OdomFieldsByHand) {
  const Parsed p = parse(kOdom);
  ASSERT_EQ(p.line.kind, CarmenLineKind::Odometry) << p.line.error;
  EXPECT_DOUBLE_EQ(p.odom.timestamp_s, 1234.5);
  EXPECT_DOUBLE_EQ(p.odom.pose.x, 1.5);
  EXPECT_DOUBLE_EQ(p.odom.pose.y, -2.25);
  EXPECT_DOUBLE_EQ(p.odom.pose.theta, 0.75);
  EXPECT_DOUBLE_EQ(p.odom.tv_mps, 0.3);
  EXPECT_DOUBLE_EQ(p.odom.rv_radps, -0.1);
}

TEST(CarmenParser, OdomErrors) {
  const Parsed p = parse("ODOM 1 2 x1 0 0 0 5 h 5");
  ASSERT_EQ(p.line.kind, CarmenLineKind::Malformed);
  EXPECT_EQ(p.line.error, "ODOM: field 3 (theta) 'x1' is not a number");
  expect_malformed("ODOM 1 2 3 0 0 0 5 h",
                   "ODOM: expected 9 fields (x y theta tv rv accel ipc_timestamp ipc_hostname logger_timestamp), got 8");
  expect_malformed("ODOM", "got 0");
  expect_malformed("ODOM 1 2 3 0 0 0 5 h 5 6", "got 10");
  expect_malformed("ODOM nan 2 3 0 0 0 5 h 5", "ODOM: field 1 (x) 'nan' is not finite");
  expect_malformed("ODOM 1 2 3 0 0 0 inf h 5", "ODOM: field 7 (ipc_timestamp) 'inf' is not finite");
  expect_malformed("ODOM 1 2 3 fast 0 0 5 h 5", "ODOM: field 4 (tv) 'fast' is not a number");
}

TEST(CarmenParser, MessagesQuoteTokensSafely) {
  const Parsed p = parse(std::string("ODOM 1 2 \x01\xff", 11) + " 0 0 0 5 h 5");
  ASSERT_EQ(p.line.kind, CarmenLineKind::Malformed);
  EXPECT_EQ(p.line.error, "ODOM: field 3 (theta) '\\x01\\xff' is not a number");
  const Parsed q = parse("ODOM 1 2 " + std::string(100, 'z') + " 0 0 0 5 h 5");
  EXPECT_EQ(q.line.error, "ODOM: field 3 (theta) '" + std::string(40, 'z') + "...' is not a number");
}

// --- Ignored lines and untouched outputs ---------------------------------------

TEST(CarmenParser, IgnoredLines) {
  for (const std::string line : {"", "   ", "\t\r", "# FLASER 1 2 3", "#", "  # comment", "PARAM robot_width 0.5",
                                 "RAWLASER1 0 -1.57 3.14 0.01 80 0.01 0 1 1.0 0 9 h 9", "flaser 1 1 0 0 0 0 0 0 1 h 1",
                                 "FLASERX 1", "ODOMETRY 1 2", "TRUEPOS 1 2 3 4 5 6 7 h 8"}) {
    const Parsed p = parse(line);
    EXPECT_EQ(p.line.kind, CarmenLineKind::Ignored) << "'" << line << "'";
    EXPECT_TRUE(p.line.error.empty());
  }
}

TEST(CarmenParser, OnlyTheMatchingOutputIsWritten) {
  LaserScan scan;
  scan.timestamp_s = -7.0;
  scan.ranges_m = {9.0f};
  OdometryRecord odom;
  odom.timestamp_s = -8.0;
  // Malformed after the ranges were read: nothing changes.
  EXPECT_EQ(parse_carmen_line("FLASER 2 1 2 0 0 0 0 0 nan 5 h 5", scan, odom).kind, CarmenLineKind::Malformed);
  EXPECT_EQ(scan.timestamp_s, -7.0);
  EXPECT_EQ(scan.ranges_m, std::vector<float>{9.0f});
  EXPECT_EQ(parse_carmen_line(kOdom, scan, odom).kind, CarmenLineKind::Odometry);
  EXPECT_EQ(scan.timestamp_s, -7.0);
  EXPECT_EQ(odom.timestamp_s, 1234.5);
  EXPECT_EQ(parse_carmen_line(flaser(3), scan, odom).kind, CarmenLineKind::Laser);
  EXPECT_EQ(odom.timestamp_s, 1234.5);
  EXPECT_EQ(scan.timestamp_s, 100.25);
  EXPECT_EQ(scan.ranges_m.size(), 3u);
}

// No input may crash the parser: random bytes and mutated valid lines.
TEST(CarmenParser, SurvivesGarbage) {
  std::mt19937 rng(42);
  const std::vector<std::string> seeds = {flaser(180), kOdom,
                                          "ROBOTLASER1 0 -1.0 1.0 0.5 80.0 0.01 0 3 1.25 nan 3.5 2 0.1 0.2 "
                                          "1 1.5 1.57 1 1 1.57 0.3 0.1 0.5 0.2 0.0 77.125 host 77.5"};
  const std::vector<std::string> junk = {"", " ", "nan", "-1", "0", "1000001", "1e308", "-", ".", "e", "FLASER",
                                         "\xff", "\0", "999999", "18446744073709551616", "3"};
  size_t counts[4] = {0, 0, 0, 0};
  for (int iter = 0; iter < 20000; ++iter) {
    std::string line;
    if (iter % 4 == 0) {
      const size_t len = rng() % 300;
      for (size_t i = 0; i < len; ++i) line += static_cast<char>(rng() % 256);
    } else {
      line = seeds[rng() % seeds.size()];
      const int edits = 1 + static_cast<int>(rng() % 4);
      for (int e = 0; e < edits; ++e) {
        // Replace the token starting at a random space with a junk token.
        size_t at = line.find(' ', rng() % (line.size() + 1));
        if (at == std::string::npos) at = line.size();
        const size_t end = line.find(' ', at + 1);
        line.replace(at, (end == std::string::npos ? line.size() : end) - at, " " + junk[rng() % junk.size()]);
      }
    }
    LaserScan scan;
    OdometryRecord odom;
    const CarmenLine r = parse_carmen_line(line, scan, odom);
    ++counts[static_cast<int>(r.kind)];
    if (r.kind == CarmenLineKind::Malformed) {
      ASSERT_FALSE(r.error.empty()) << line;
    }
    if (r.kind == CarmenLineKind::Laser) {
      ASSERT_FALSE(scan.ranges_m.empty());
    }
  }
  EXPECT_GT(counts[static_cast<int>(CarmenLineKind::Malformed)], 1000u);
  EXPECT_GT(counts[static_cast<int>(CarmenLineKind::Ignored)], 1000u);
}

// --- Writer round trip ---------------------------------------------------------

TEST(CarmenWriter, OdomLineExactText) {
  OdometryRecord o;
  o.timestamp_s = 12.5;
  o.pose = {1.0, 2.0, 0.5};
  o.tv_mps = 0.3;
  o.rv_radps = -0.1;
  EXPECT_EQ(format_odom_line(o), "ODOM 1.000000 2.000000 0.500000 0.300000 -0.100000 0.000000 12.500000 sim 12.500000");
  EXPECT_EQ(format_odom_line(o, "nohost").substr(69), " nohost 12.500000");
}

TEST(CarmenWriter, FlaserLineExactText) {
  LaserScan s;
  s.timestamp_s = 3.25;
  s.odometry = {1.0, -2.0, 0.0};
  s.laser_offset = {0.5, 0.0, 0.0};
  s.start_angle_rad = -kPi / 2;
  s.angle_increment_rad = kPi / 2;
  s.ranges_m = {1.0f, 2.345f};
  EXPECT_EQ(format_flaser_line(s),
            "FLASER 2 1.00 2.35 1.500000 -2.000000 0.000000 1.000000 -2.000000 0.000000 3.250000 sim 3.250000");
}

TEST(CarmenWriter, RobotLaser1LineRoundTripsAnyFieldOfView) {
  LaserScan s;
  s.timestamp_s = 1000.25;
  s.odometry = {1.0, -2.0, 0.5};
  s.laser_offset = {0.2, 0.0, 0.0};
  s.start_angle_rad = -kPi;  // 360 degrees: 4 beams every 90
  s.angle_increment_rad = kPi / 2;
  s.ranges_m = {1.0f, 2.5f, 81.83f, 0.25f};
  const std::string text = format_robotlaser1_line(s, 81.83);
  EXPECT_EQ(text.substr(0, 70), "ROBOTLASER1 0 -3.141592654 4.712388980 1.570796327 81.830000 0.01 0 4 ");
  const Parsed p = parse(text);
  ASSERT_EQ(p.line.kind, CarmenLineKind::Laser) << p.line.error;
  EXPECT_EQ(p.scan.ranges_m, s.ranges_m);
  EXPECT_EQ(p.scan.start_angle_rad, f32(-kPi));
  EXPECT_EQ(p.scan.angle_increment_rad, f32(kPi / 2));
  EXPECT_NEAR(p.scan.odometry.theta, 0.5, 1e-6);
  EXPECT_NEAR(p.scan.laser_offset.x, 0.2, 1e-5);
  EXPECT_NEAR(p.scan.laser_offset.y, 0.0, 1e-5);
  EXPECT_NEAR(p.scan.timestamp_s, 1000.25, 1e-6);
}

TEST(CarmenWriter, RoundTripThroughTheParser) {
  for (const int n : {180, 181, 361}) {
    LaserScan s;
    s.timestamp_s = 976052857.337530;
    s.odometry = {12.345678, -3.5, -2.75};
    s.laser_offset = {0.1, -0.05, 0.02};
    s.start_angle_rad = -kPi / 2;
    s.angle_increment_rad = (n % 2) ? kPi / (n - 1) : kPi / n;
    for (int i = 0; i < n; ++i) s.ranges_m.push_back(static_cast<float>((i * 37 % 8183) / 100.0));
    const std::string text = format_flaser_line(s, "nohost");
    const Parsed p = parse(text);
    ASSERT_EQ(p.line.kind, CarmenLineKind::Laser) << p.line.error;
    EXPECT_EQ(p.scan.ranges_m, s.ranges_m);  // 2-decimal floats survive exactly
    EXPECT_NEAR(p.scan.timestamp_s, s.timestamp_s, 1e-6);
    EXPECT_NEAR(p.scan.odometry.x, s.odometry.x, 1e-6);
    EXPECT_NEAR(p.scan.odometry.y, s.odometry.y, 1e-6);
    EXPECT_NEAR(p.scan.odometry.theta, s.odometry.theta, 1e-6);
    EXPECT_NEAR(p.scan.laser_offset.x, s.laser_offset.x, 1e-5);
    EXPECT_NEAR(p.scan.laser_offset.y, s.laser_offset.y, 1e-5);
    EXPECT_NEAR(p.scan.laser_offset.theta, s.laser_offset.theta, 1e-5);
    EXPECT_EQ(p.scan.angle_increment_rad, f32(s.angle_increment_rad));
    EXPECT_EQ(format_flaser_line(p.scan, "nohost").substr(0, 6 + 4 + 5 * 50), text.substr(0, 6 + 4 + 5 * 50));
  }
  OdometryRecord o;
  o.timestamp_s = 70.2899;
  o.pose = {-1.25, 0.125, 3.0};
  o.tv_mps = 0.5;
  o.rv_radps = 0.25;
  const Parsed q = parse(format_odom_line(o));
  ASSERT_EQ(q.line.kind, CarmenLineKind::Odometry) << q.line.error;
  EXPECT_DOUBLE_EQ(q.odom.timestamp_s, o.timestamp_s);
  EXPECT_DOUBLE_EQ(q.odom.pose.x, o.pose.x);
  EXPECT_DOUBLE_EQ(q.odom.pose.theta, o.pose.theta);
  EXPECT_DOUBLE_EQ(q.odom.rv_radps, o.rv_radps);
}

TEST(CarmenWriter, SpecialRangesRoundTrip) {
  LaserScan s;
  s.start_angle_rad = -kPi / 2;
  s.angle_increment_rad = kPi / 4;
  s.ranges_m = {std::nanf(""), INFINITY, -1.0f, 0.0f};
  const Parsed p = parse(format_flaser_line(s));
  ASSERT_EQ(p.line.kind, CarmenLineKind::Laser) << p.line.error;
  EXPECT_TRUE(std::isnan(p.scan.ranges_m[0]));
  EXPECT_TRUE(std::isinf(p.scan.ranges_m[1]));
  EXPECT_EQ(p.scan.ranges_m[2], -1.0f);
  EXPECT_EQ(p.scan.ranges_m[3], 0.0f);
}

TEST(CarmenWriter, RejectsWhatFlaserCannotHold) {
  LaserScan s;
  s.start_angle_rad = -kPi / 2;
  s.angle_increment_rad = kPi / 180;
  s.ranges_m.assign(90, 1.0f);  // only 90 degrees
  EXPECT_THROW(format_flaser_line(s), std::invalid_argument);
  s.ranges_m.assign(180, 1.0f);
  EXPECT_NO_THROW(format_flaser_line(s));
  s.start_angle_rad = -1.0;
  EXPECT_THROW(format_flaser_line(s), std::invalid_argument);
  s.start_angle_rad = -kPi / 2;
  EXPECT_THROW(format_flaser_line(s, "two words"), std::invalid_argument);
  EXPECT_THROW(format_flaser_line(s, ""), std::invalid_argument);
  s.odometry.x = NAN;
  EXPECT_THROW(format_flaser_line(s), std::invalid_argument);
  s.odometry.x = 0;
  s.ranges_m.clear();
  EXPECT_THROW(format_flaser_line(s), std::invalid_argument);
  OdometryRecord o;
  o.timestamp_s = INFINITY;
  EXPECT_THROW(format_odom_line(o), std::invalid_argument);
}

}  // namespace
}  // namespace rbpf
