// CarmenReader: scans in order, stats, warnings, strict mode, truncated .gz,
// and (when present) a full benchmark log.
#include "io/log/carmen_reader.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "io/log/line_source.h"
#include "io_test_util.h"

namespace rbpf {
namespace {

using test::TempDir;

const char* const kLog =
    "# a CARMEN log\n"                                                   // 1 ignored
    "PARAM robot_width 0.5\n"                                            // 2 ignored
    "ODOM 0.5 0 0 0 0 0 10.0 h 10.0\n"                                   // 3 odometry
    "FLASER 2 1.0 2.0 0.5 0 0 0.5 0 0 10.1 h 10.1\n"                     // 4 scan 1
    "FLASER 2 1.0 abc 0.5 0 0 0.5 0 0 10.2 h 10.2\n"                     // 5 malformed
    "\n"                                                                 // 6 ignored
    "ODOM 1.5 0 0 0 0 0 10.3 h 10.3\r\n"                                 // 7 odometry
    "ODOM 1.5 0 0 0 0 0 10.4 h\n"                                        // 8 malformed
    "FLASER 3 1.0 2.0 3.0 1.5 0 0.5 1.5 0 0.5 10.5 h 10.5\n";            // 9 scan 2

TEST(CarmenReader, ScansStatsAndWarnings) {
  TempDir dir;
  const std::string path = dir.file("log.clf");
  test::write_bytes(path, kLog);
  std::vector<std::string> warnings;
  CarmenReaderOptions opt;
  opt.on_warning = [&](const std::string& w) { warnings.push_back(w); };
  CarmenReader reader(path, opt);
  EXPECT_EQ(reader.last_odometry().timestamp_s, 0.0);

  LaserScan scan;
  ASSERT_TRUE(reader.next_scan(scan));
  EXPECT_DOUBLE_EQ(scan.timestamp_s, 10.1);
  EXPECT_EQ(scan.ranges_m, (std::vector<float>{1.0f, 2.0f}));
  EXPECT_DOUBLE_EQ(reader.last_odometry().timestamp_s, 10.0);
  EXPECT_DOUBLE_EQ(reader.last_odometry().pose.x, 0.5);
  EXPECT_EQ(reader.stats().lines, 4u);
  EXPECT_GT(reader.progress(), 0.0);

  ASSERT_TRUE(reader.next_scan(scan));
  EXPECT_DOUBLE_EQ(scan.timestamp_s, 10.5);
  EXPECT_EQ(scan.ranges_m.size(), 3u);
  EXPECT_DOUBLE_EQ(scan.odometry.x, 1.5);
  EXPECT_DOUBLE_EQ(reader.last_odometry().timestamp_s, 10.3);

  EXPECT_FALSE(reader.next_scan(scan));
  EXPECT_FALSE(reader.next_scan(scan));
  const CarmenReaderStats& st = reader.stats();
  EXPECT_EQ(st.lines, 9u);
  EXPECT_EQ(st.laser_scans, 2u);
  EXPECT_EQ(st.odometry, 2u);
  EXPECT_EQ(st.ignored, 3u);
  EXPECT_EQ(st.malformed, 2u);
  EXPECT_TRUE(st.stream_error.empty());
  EXPECT_DOUBLE_EQ(reader.progress(), 1.0);
  ASSERT_EQ(warnings.size(), 2u);
  EXPECT_EQ(warnings[0], path + ":5: FLASER: field 3 (range 2 of 2) 'abc' is not a number");
  EXPECT_EQ(warnings[1], path + ":8: ODOM: expected 9 fields (x y theta tv rv accel ipc_timestamp ipc_hostname "
                                "logger_timestamp), got 8");
}

TEST(CarmenReader, StrictThrowsOnTheFirstMalformedLine) {
  TempDir dir;
  const std::string path = dir.file("log.clf");
  test::write_bytes(path, kLog);
  CarmenReaderOptions opt;
  opt.strict = true;
  CarmenReader reader(path, opt);
  LaserScan scan;
  ASSERT_TRUE(reader.next_scan(scan));
  try {
    reader.next_scan(scan);
    FAIL() << "no exception";
  } catch (const CarmenError& e) {
    EXPECT_EQ(std::string(e.what()), path + ":5: FLASER: field 3 (range 2 of 2) 'abc' is not a number");
  }
  EXPECT_EQ(reader.stats().malformed, 1u);
}

// A line past LineSource::kMaxLineBytes (a corrupt log with no newline for
// hundreds of megabytes) is not held in memory: it is reported as malformed,
// with its number, and the lines after it are read.
TEST(CarmenReader, OverlongLineIsReportedAndSkipped) {
  TempDir dir;
  const std::string path = dir.file("log.clf");
  std::string text = "FLASER 2 1.0 2.0 0.5 0 0 0.5 0 0 10.1 h 10.1\n";
  text += "FLASER 2 " + std::string(LineSource::kMaxLineBytes, '7') + "\n";
  text += "FLASER 2 1.0 2.0 0.6 0 0 0.6 0 0 10.3 h 10.3\n";
  test::write_bytes(path, text);
  std::vector<std::string> warnings;
  CarmenReaderOptions opt;
  opt.on_warning = [&](const std::string& w) { warnings.push_back(w); };
  CarmenReader reader(path, opt);
  LaserScan scan;
  ASSERT_TRUE(reader.next_scan(scan));
  ASSERT_TRUE(reader.next_scan(scan));
  EXPECT_DOUBLE_EQ(scan.timestamp_s, 10.3);
  EXPECT_FALSE(reader.next_scan(scan));
  EXPECT_EQ(reader.stats().malformed, 1u);
  ASSERT_EQ(warnings.size(), 1u);
  EXPECT_EQ(warnings[0], path + ":2: line longer than 32 MiB, not read");
}

TEST(CarmenReader, GzipLogReadsTheSame) {
  TempDir dir;
  const std::string path = dir.file("log.clf.gz");
  test::write_gz(path, kLog);
  CarmenReader reader(path);
  LaserScan scan;
  size_t n = 0;
  while (reader.next_scan(scan)) ++n;
  EXPECT_EQ(n, 2u);
  EXPECT_EQ(reader.stats().malformed, 2u);
  EXPECT_TRUE(reader.stats().stream_error.empty());
}

TEST(CarmenReader, TruncatedGzipKeepsTheScansBeforeTheBreak) {
  TempDir dir;
  std::string text;
  for (int i = 0; i < 20000; ++i) {
    text += "ODOM " + std::to_string(i) + " 0 0 0 0 0 " + std::to_string(i) + ".5 h 0\n";
    text += "FLASER 3 " + std::to_string(i % 7) + ".25 2 3 " + std::to_string(i) + " 0 0 " +
            std::to_string(i) + " 0 0 " + std::to_string(i) + ".75 h 0\n";
  }
  const std::string full = dir.file("full.gz");
  test::write_gz(full, text);
  const std::string bytes = test::read_bytes(full);
  const std::string cut = dir.file("cut.gz");
  test::write_bytes(cut, bytes.substr(0, bytes.size() / 2));

  CarmenReader reader(cut);
  LaserScan scan;
  size_t n = 0;
  while (reader.next_scan(scan)) {
    ASSERT_DOUBLE_EQ(scan.timestamp_s, static_cast<double>(n) + 0.75);  // in order, none skipped
    ASSERT_DOUBLE_EQ(scan.odometry.x, static_cast<double>(n));
    ++n;
  }
  EXPECT_GT(n, 1000u);
  EXPECT_LT(n, 20000u);
  EXPECT_EQ(reader.stats().malformed, 0u);  // the torn line is not parsed
  EXPECT_EQ(reader.stats().stream_error.rfind(cut + ": gzip stream truncated after line ", 0), 0u)
      << reader.stats().stream_error;
}

TEST(CarmenReader, MissingFileThrows) {
  TempDir dir;
  EXPECT_THROW(CarmenReader reader(dir.file("missing.clf")), std::runtime_error);
}

// The real intel log: counts from SOURCES.md, and parsing speed.
TEST(CarmenReader, IntelBenchmarkLog) {
  const std::string path = test::dataset_path("intel.clf.gz");
  if (path.empty()) GTEST_SKIP() << "intel.clf.gz not found (set RBPF_DATASETS or add ../shared/datasets)";
  const auto t0 = std::chrono::steady_clock::now();
  CarmenReader reader(path, {true, {}, {}});
  LaserScan scan;
  size_t beams_ok = 0;
  double first_t = 0.0, last_t = 0.0;
  float max_range = 0.0f;
  while (reader.next_scan(scan)) {
    if (reader.stats().laser_scans == 1) first_t = scan.timestamp_s;
    last_t = scan.timestamp_s;
    beams_ok += scan.ranges_m.size() == 180;
    for (float r : scan.ranges_m) max_range = std::max(max_range, r);
  }
  const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const CarmenReaderStats& st = reader.stats();
  EXPECT_EQ(st.lines, 40546u);
  EXPECT_EQ(st.laser_scans, 13631u);
  EXPECT_EQ(st.odometry, 26915u);
  EXPECT_EQ(st.malformed, 0u);
  EXPECT_EQ(beams_ok, 13631u);
  EXPECT_TRUE(st.stream_error.empty()) << st.stream_error;
  EXPECT_DOUBLE_EQ(first_t, 976052857.337530);
  EXPECT_DOUBLE_EQ(last_t, 976055548.624744);
  EXPECT_FLOAT_EQ(max_range, 81.83f);
  EXPECT_DOUBLE_EQ(reader.progress(), 1.0);
  RecordProperty("parse_seconds", std::to_string(secs));
  std::printf("intel.clf.gz (16.7 MB uncompressed) read in %.3f s\n", secs);
}

}  // namespace
}  // namespace rbpf
