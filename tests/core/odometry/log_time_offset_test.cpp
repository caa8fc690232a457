// LogTimeOffset on a hand-made log: a robot whose speed and turn rate keep
// changing, one scan every 0.2 s whose embedded odometry is the true pose of
// t + latency (odometry running ahead of the laser), and a filter update every
// fifth scan whose match is the true pose at t, as a filter matching perfectly
// reports. The offset that explains it is -latency: the scan at t needs the
// log's odometry of t - latency.
#include "core/odometry/log_time_offset.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

namespace rbpf {
namespace {

// The true path, integrated every millisecond.
struct TruePath {
  static constexpr double kDt = 0.001;
  std::vector<Pose2> poses;  // poses[i] at i * kDt
  explicit TruePath(double duration_s) {
    Pose2 p;
    const int n = static_cast<int>(duration_s / kDt);
    for (int i = 0; i <= n; ++i) {
      poses.push_back(p);
      const double t = i * kDt;
      const double v = 0.3 + 0.2 * std::sin(0.7 * t), w = 0.5 * std::sin(0.4 * t + 0.3 * std::sin(1.3 * t));
      p = compose(p, {v * kDt, 0.0, w * kDt});
    }
  }
  const Pose2& at(double t_s) const { return poses[static_cast<size_t>(std::lround(t_s / kDt))]; }
};

constexpr double kFirstScan_s = 1.0, kScanPeriod_s = 0.2;
constexpr int kScans = 1000;  // 200 s: about 200 updates

LaserScan scan_at(const TruePath& path, int i, double latency_s) {
  LaserScan s;
  s.timestamp_s = kFirstScan_s + i * kScanPeriod_s;
  s.odometry = path.at(s.timestamp_s + latency_s);
  return s;
}

struct Outcome {
  LogTimeOffsetReport report;
  std::vector<LaserScan> popped;
};

// Pushes the log, pops what is ready after each scan, reports an update for
// every fifth scan popped, its match off the true pose by up to match_error_m
// in x and y and match_error_m rad in heading (uniform, a fixed seed).
Outcome run(double latency_s, const LogTimeOffsetParams& params = {}, double match_error_m = 0.0) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> error(-match_error_m, match_error_m);
  const TruePath path(kFirstScan_s + kScans * kScanPeriod_s + 1.0);
  LogTimeOffset offset(params);
  Outcome out;
  auto drain = [&] {
    LaserScan s;
    while (offset.pop(s)) {
      if (out.popped.size() % 5 == 0) {
        const Pose2 truth = path.at(s.timestamp_s);
        const Pose2 matched{truth.x + error(rng), truth.y + error(rng), truth.theta + error(rng)};
        offset.report_update(s.timestamp_s, matched);
      }
      out.popped.push_back(s);
    }
  };
  for (int i = 0; i < kScans; ++i) {
    offset.push(scan_at(path, i, latency_s));
    drain();
  }
  offset.finish();
  drain();
  out.report = offset.report();
  return out;
}

TEST(LogTimeOffset, FindsAndAppliesALatencyOfATenthOfASecond) {
  const TruePath path(kFirstScan_s + kScans * kScanPeriod_s + 1.0);
  const Outcome o = run(0.1);
  ASSERT_TRUE(o.report.decided);
  ASSERT_TRUE(o.report.at_decision.valid);
  EXPECT_NEAR(o.report.at_decision.offset_s, -0.1, 0.02);
  EXPECT_NEAR(o.report.estimate.offset_s, -0.1, 0.02);
  EXPECT_LT(o.report.at_decision.uncertainty_s, 0.02);
  ASSERT_TRUE(o.report.applied);
  EXPECT_EQ(o.report.applied_s, o.report.at_decision.offset_s);
  ASSERT_EQ(o.popped.size(), static_cast<size_t>(kScans));
  // Before the decision each scan has its own odometry, the true pose 0.1 s
  // ahead; after it, the log's odometry at t + d, close to the true pose at t
  // (the stream is interpolated between scans 0.2 s apart: a few mm of error
  // at 0.5 m/s where the speed and the turn change).
  size_t retimed = 0;
  for (const LaserScan& s : o.popped) {
    const Pose2 ahead = path.at(s.timestamp_s + 0.1), truth = path.at(s.timestamp_s);
    if (s.timestamp_s <= o.report.applied_from_s) {
      EXPECT_EQ(s.odometry.x, ahead.x);
      EXPECT_EQ(s.odometry.theta, ahead.theta);
    } else if (s.timestamp_s > kFirstScan_s + 1.0 && s.timestamp_s < kFirstScan_s + (kScans - 2) * kScanPeriod_s) {
      ++retimed;
      EXPECT_NEAR(s.odometry.x, truth.x, 0.012) << s.timestamp_s;
      EXPECT_NEAR(s.odometry.y, truth.y, 0.012) << s.timestamp_s;
      EXPECT_NEAR(s.odometry.theta, truth.theta, 0.012) << s.timestamp_s;
    }
  }
  EXPECT_GT(retimed, 300u);
}

TEST(LogTimeOffset, FindsTheLatencyThroughMatchErrors) {
  // Matches off by up to 2 cm and 0.02 rad, as a filter's are.
  const Outcome o = run(0.1, {}, 0.02);
  ASSERT_TRUE(o.report.applied);
  EXPECT_NEAR(o.report.applied_s, -0.1, 0.02);
  EXPECT_GT(o.report.at_decision.uncertainty_s, 0.0);
}

TEST(LogTimeOffset, FindsALatencyTheOtherWay) {
  // Odometry behind the laser: the scan at t needs the log's odometry of a
  // later scan, which pop() waits for.
  const Outcome o = run(-0.1);
  ASSERT_TRUE(o.report.applied);
  EXPECT_NEAR(o.report.applied_s, 0.1, 0.02);
  EXPECT_EQ(o.popped.size(), static_cast<size_t>(kScans));
}

TEST(LogTimeOffset, WithoutLatencyEveryScanPassesUnchanged) {
  const TruePath path(kFirstScan_s + kScans * kScanPeriod_s + 1.0);
  const Outcome o = run(0.0);
  ASSERT_TRUE(o.report.decided);
  EXPECT_NEAR(o.report.at_decision.offset_s, 0.0, 0.005);
  EXPECT_FALSE(o.report.applied);
  EXPECT_EQ(o.report.applied_s, 0.0);
  ASSERT_EQ(o.popped.size(), static_cast<size_t>(kScans));
  for (size_t i = 0; i < o.popped.size(); ++i) {
    const LaserScan expected = scan_at(path, static_cast<int>(i), 0.0);
    EXPECT_EQ(o.popped[i].timestamp_s, expected.timestamp_s);
    EXPECT_EQ(o.popped[i].odometry.x, expected.odometry.x);
    EXPECT_EQ(o.popped[i].odometry.y, expected.odometry.y);
    EXPECT_EQ(o.popped[i].odometry.theta, expected.odometry.theta);
  }
}

TEST(LogTimeOffset, AnOffsetBelowTheFloorIsNotApplied) {
  LogTimeOffsetParams p;
  p.min_offset_s = 0.15;
  const Outcome o = run(0.1, p);
  EXPECT_TRUE(o.report.decided);
  EXPECT_NEAR(o.report.at_decision.offset_s, -0.1, 0.02);
  EXPECT_FALSE(o.report.applied);
}

TEST(LogTimeOffset, AnOffsetNearTheGridsEdgeIsNotApplied) {
  // max_offset_s = 0.15: the estimate of -0.1 lies 0.05 s inside the grid,
  // which is fewer than edge_sigmas = 0.05 / uncertainty_s of it.
  LogTimeOffsetParams p;
  p.fit_params.max_offset_s = 0.15;
  const Outcome near = run(0.1, p);
  ASSERT_TRUE(near.report.at_decision.valid);
  EXPECT_NEAR(near.report.at_decision.offset_s, -0.1, 0.02);
  EXPECT_TRUE(near.report.applied);
  p.edge_sigmas = 1.01 * (0.15 + near.report.at_decision.offset_s) / near.report.at_decision.uncertainty_s;
  EXPECT_FALSE(run(0.1, p).report.applied);
}

TEST(LogTimeOffset, WithTheFitOffNothingIsDecided) {
  LogTimeOffsetParams p;
  p.fit = false;
  const Outcome o = run(0.1, p);
  EXPECT_FALSE(o.report.decided);
  EXPECT_FALSE(o.report.applied);
  EXPECT_NEAR(o.report.estimate.offset_s, -0.1, 0.02);  // still estimated, for the summary
}

TEST(LogTimeOffset, AGivenOffsetIsAppliedFromTheFirstScanAndNotRefitted) {
  const TruePath path(kFirstScan_s + kScans * kScanPeriod_s + 1.0);
  LogTimeOffsetParams p;
  p.laser_time_offset_s = -0.1;
  const Outcome o = run(0.1, p);
  EXPECT_FALSE(o.report.decided);
  EXPECT_FALSE(o.report.applied);
  EXPECT_EQ(o.report.applied_s, -0.1);
  // Scan 0 at 1.0 s: before the log's first pose, which it gets.
  EXPECT_EQ(o.popped[0].odometry.x, path.at(1.1).x);
  // Scan 4 at 1.8 s: 1.7 s in the log, halfway between scans 3 and 4 whose
  // poses are the true ones of 1.7 and 1.9 s: their mean.
  const Pose2 a = path.at(1.7), b = path.at(1.9);
  EXPECT_NEAR(o.popped[4].odometry.x, 0.5 * (a.x + b.x), 1e-9);
  EXPECT_NEAR(o.popped[4].odometry.y, 0.5 * (a.y + b.y), 1e-9);
  EXPECT_NEAR(o.popped[4].odometry.theta, 0.5 * (a.theta + b.theta), 1e-9);
}

TEST(LogTimeOffset, RefusesABadOffset) {
  LogTimeOffsetParams p;
  p.laser_time_offset_s = NAN;
  EXPECT_THROW(LogTimeOffset{p}, std::invalid_argument);
  p.laser_time_offset_s = 11.0;
  EXPECT_THROW(LogTimeOffset{p}, std::invalid_argument);
  p.laser_time_offset_s = 0.0;
  p.min_sigmas = -1.0;
  EXPECT_THROW(LogTimeOffset{p}, std::invalid_argument);
  p.min_sigmas = 5.0;
  p.edge_sigmas = NAN;
  EXPECT_THROW(LogTimeOffset{p}, std::invalid_argument);
}

}  // namespace
}  // namespace rbpf
