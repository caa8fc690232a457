// Fuzz target: parse_carmen_line on one line of arbitrary bytes.
//
// The contract (src/io/log/carmen_parser.h): never throws, never crashes; a line
// it cannot use is Malformed with a message naming the record type; the
// output it does not fill is left untouched. Checked besides the sanitizers:
//  - Laser: no message, 1..1000000 ranges, finite timestamp, odometry,
//    laser offset and beam angles, odometry angle in (-pi, pi]; ODOM likewise; Laser leaves `odom`
//    untouched, Odometry leaves `scan` untouched, Malformed/Ignored leave both;
//  - Malformed: the message starts with "FLASER: ", "ROBOTLASER1: " or
//    "ODOM: " after the line's first field, and is printable ASCII;
//  - Ignored: the first field is none of the three types (or starts with '#');
//  - parsing the same line twice gives the same result (the parser keeps
//    thread-local scratch buffers between calls).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "carmen_compare.h"
#include "fuzz_util.h"
#include "io/log/carmen_parser.h"

namespace {

using rbpf::CarmenLine;
using rbpf::CarmenLineKind;
using rbpf::LaserScan;
using rbpf::OdometryRecord;
using rbpf::Pose2;
using rbpf::fuzz::same;

// Values the parser never produces, to see whether it wrote an output.
LaserScan sentinel_scan() {
  LaserScan s;
  s.timestamp_s = -12345.5;
  s.odometry = {7, 8, 0.25};
  s.laser_offset = {-1, -2, -0.5};
  s.start_angle_rad = 42;
  s.angle_increment_rad = 43;
  s.ranges_m = {1.5f, 2.5f};
  return s;
}

OdometryRecord sentinel_odom() {
  OdometryRecord o;
  o.timestamp_s = -54321.25;
  o.pose = {3, 4, -0.75};
  o.tv_mps = 99;
  o.rv_radps = -99;
  return o;
}

bool finite_pose(const Pose2& p) { return std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.theta); }
bool normalized(double a) { return a > -rbpf::kPi - 1e-12 && a <= rbpf::kPi + 1e-12; }

// The first white-space separated field, as the parser splits.
std::string_view first_field(std::string_view line) {
  auto space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f'; };
  size_t i = 0;
  while (i < line.size() && space(line[i])) ++i;
  size_t j = i;
  while (j < line.size() && !space(line[j])) ++j;
  return line.substr(i, j - i);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view line(reinterpret_cast<const char*>(data), size);
  const LaserScan scan0 = sentinel_scan();
  const OdometryRecord odom0 = sentinel_odom();
  LaserScan scan = scan0;
  OdometryRecord odom = odom0;
  const CarmenLine r = rbpf::parse_carmen_line(line, scan, odom);

  const std::string_view type = first_field(line);
  const bool known = type == "FLASER" || type == "ROBOTLASER1" || type == "ODOM";
  switch (r.kind) {
    case CarmenLineKind::Laser:
      FUZZ_CHECK(type == "FLASER" || type == "ROBOTLASER1", std::string(type));
      FUZZ_CHECK(r.error.empty(), r.error);
      FUZZ_CHECK(!scan.ranges_m.empty() && scan.ranges_m.size() <= 1000000, std::to_string(scan.ranges_m.size()));
      FUZZ_CHECK(std::isfinite(scan.timestamp_s), std::to_string(scan.timestamp_s));
      FUZZ_CHECK(finite_pose(scan.odometry) && normalized(scan.odometry.theta), "odometry");
      // The parser rejects non-finite poses and angles, so what it computes
      // from them must be finite too (else the filter silently drops the scan).
      FUZZ_CHECK(finite_pose(scan.laser_offset), "laser_offset not finite");
      FUZZ_CHECK(std::isfinite(scan.start_angle_rad) && std::isfinite(scan.angle_increment_rad),
                 std::to_string(scan.start_angle_rad) + " " + std::to_string(scan.angle_increment_rad));
      FUZZ_CHECK(same(odom, odom0), "a laser line changed the odometry output");
      break;
    case CarmenLineKind::Odometry:
      FUZZ_CHECK(type == "ODOM", std::string(type));
      FUZZ_CHECK(r.error.empty(), r.error);
      FUZZ_CHECK(std::isfinite(odom.timestamp_s), std::to_string(odom.timestamp_s));
      FUZZ_CHECK(finite_pose(odom.pose) && normalized(odom.pose.theta), "pose");
      FUZZ_CHECK(same(scan, scan0), "an ODOM line changed the scan output");
      break;
    case CarmenLineKind::Malformed:
      FUZZ_CHECK(known, "Malformed for an unknown type: " + r.error);
      FUZZ_CHECK(r.error.rfind(std::string(type) + ": ", 0) == 0, r.error);
      FUZZ_CHECK(rbpf::fuzz::printable(r.error), r.error);
      FUZZ_CHECK(same(scan, scan0) && same(odom, odom0), "a malformed line changed an output");
      break;
    case CarmenLineKind::Ignored:
      FUZZ_CHECK(!known, "a " + std::string(type) + " line was ignored");
      FUZZ_CHECK(r.error.empty(), r.error);
      FUZZ_CHECK(same(scan, scan0) && same(odom, odom0), "an ignored line changed an output");
      break;
  }

  // Same line again, from fresh outputs: same answer.
  LaserScan scan2 = scan0;
  OdometryRecord odom2 = odom0;
  const CarmenLine r2 = rbpf::parse_carmen_line(line, scan2, odom2);
  FUZZ_CHECK(r2.kind == r.kind && r2.error == r.error, "second parse: " + r2.error);
  FUZZ_CHECK(same(scan2, scan) && same(odom2, odom), "second parse gave other values");
  return 0;
}
