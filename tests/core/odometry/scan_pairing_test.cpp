// ScanPairing on hand-made odometry streams: the wall time is passed in, so
// each wait runs out exactly when the test says. Unless a test says otherwise
// the odometry moves at 0.5 m/s along x (x = 1.0 at 10.00 s, 1.01 at 10.02 s)
// and turns at 1 rad/s (theta = 0 at 10.00 s, 0.02 at 10.02 s).
#include "core/odometry/scan_pairing.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

namespace rbpf {
namespace {

LaserScan beams() {
  LaserScan s;
  s.start_angle_rad = -0.1;
  s.angle_increment_rad = 0.1;
  s.ranges_m = {1.0f, 2.0f, 3.0f};
  return s;
}

ScanPairingParams params(double wait_s = 0.05) {
  ScanPairingParams p;
  p.odometry_wait_s = wait_s;
  p.max_pending = 100;
  return p;
}

Pose2 pose(double x, double theta = 0.0) { return Pose2{x, 0.0, theta}; }

// The default stream's two messages, received at wall time 0.
void two_messages(ScanPairing& pairing) {
  pairing.add_odometry(10.00, pose(1.00, 0.00), 0.0);
  pairing.add_odometry(10.02, pose(1.01, 0.02), 0.0);
}

TEST(ScanPairingTest, InterpolatesAtTheStampPlusTheOffsetOnceTheNextMessageCame) {
  ScanPairingParams p = params();
  p.laser_time_offset_s = 0.002;  // the laser stamps 2 ms early
  ScanPairing pairing(p);
  pairing.add_odometry(10.00, pose(1.00, 0.00), 0.0);
  pairing.add_scan(beams(), 10.003, 0.0);  // at 10.005 s: past the newest message, it waits
  EXPECT_TRUE(pairing.has_waiting());
  EXPECT_FALSE(pairing.has_ready());
  pairing.add_odometry(10.02, pose(1.01, 0.02), 0.01);  // a quarter of the way from 10.00 to 10.02
  EXPECT_FALSE(pairing.has_waiting());
  LaserScan scan;
  ASSERT_TRUE(pairing.take(scan));
  EXPECT_DOUBLE_EQ(scan.timestamp_s, 10.005);
  EXPECT_NEAR(scan.odometry.x, 1.0025, 1e-12);
  EXPECT_EQ(scan.odometry.y, 0.0);
  EXPECT_NEAR(scan.odometry.theta, 0.005, 1e-12);
  EXPECT_EQ(scan.ranges_m.size(), 3u);  // the caller's fields are kept
  EXPECT_EQ(scan.start_angle_rad, -0.1);
  EXPECT_FALSE(pairing.take(scan));
  EXPECT_EQ(pairing.stats().extrapolated, 0);
}

TEST(ScanPairingTest, AScanAtAMessagesTimeGetsThatMessage) {
  ScanPairing pairing(params());
  two_messages(pairing);
  pairing.add_scan(beams(), 10.00, 0.0);  // between two messages, at the first: paired at once
  pairing.add_scan(beams(), 10.02, 0.0);  // at the newest: paired at once too
  LaserScan scan;
  ASSERT_TRUE(pairing.take(scan));
  EXPECT_EQ(scan.odometry.x, 1.00);
  ASSERT_TRUE(pairing.take(scan));
  EXPECT_EQ(scan.odometry.x, 1.01);
  EXPECT_EQ(scan.odometry.theta, 0.02);
}

TEST(ScanPairingTest, ExtrapolatesWithinTheBoundWhenTheWaitRunsOut) {
  ScanPairing pairing(params(0.05));
  two_messages(pairing);
  pairing.add_scan(beams(), 10.024, 1.0);  // 4 ms past the newest: waits until wall 1.05
  pairing.expire(1.049);
  EXPECT_TRUE(pairing.has_waiting());
  EXPECT_FALSE(pairing.has_ready());
  pairing.expire(1.05);
  EXPECT_FALSE(pairing.has_waiting());
  LaserScan scan;
  ASSERT_TRUE(pairing.take(scan));
  // The last segment's velocity: 0.5 m/s and 1 rad/s for 4 ms.
  EXPECT_NEAR(scan.odometry.x, 1.012, 1e-12);
  EXPECT_NEAR(scan.odometry.theta, 0.024, 1e-12);
  EXPECT_EQ(pairing.stats().extrapolated, 1);
}

TEST(ScanPairingTest, AWaitingScanIsInterpolatedWhenTheNextMessageComesInTime) {
  ScanPairing pairing(params(0.05));
  two_messages(pairing);
  pairing.add_scan(beams(), 10.03, 0.0);
  pairing.add_odometry(10.04, pose(1.02, 0.04), 0.04);  // before the wait ran out
  LaserScan scan;
  ASSERT_TRUE(pairing.take(scan));
  EXPECT_NEAR(scan.odometry.x, 1.015, 1e-12);
  EXPECT_NEAR(scan.odometry.theta, 0.03, 1e-12);
  EXPECT_EQ(pairing.stats().extrapolated, 0);
}

TEST(ScanPairingTest, DropsAScanBeyondTheExtrapolationBoundWhenTheWaitRunsOut) {
  ScanPairing pairing(params(0.05));
  two_messages(pairing);
  pairing.add_scan(beams(), 10.2, 0.0);  // 0.18 s past the newest, over the 0.05 s bound
  pairing.expire(0.04);
  EXPECT_TRUE(pairing.has_waiting());
  pairing.expire(0.05);
  EXPECT_FALSE(pairing.has_waiting());
  EXPECT_FALSE(pairing.has_ready());
  EXPECT_EQ(pairing.stats().odometry_timeout, 1);
  EXPECT_EQ(pairing.stats().extrapolated, 0);
}

TEST(ScanPairingTest, AScanBeforeAnyOdometryWaitsAndIsThenCounted) {
  ScanPairing pairing(params(0.05));
  pairing.add_scan(beams(), 10.0, 0.0);
  pairing.expire(0.01);
  EXPECT_TRUE(pairing.has_waiting());
  EXPECT_EQ(pairing.stats().without_odometry, 0);
  pairing.expire(0.05);
  EXPECT_FALSE(pairing.has_waiting());
  EXPECT_EQ(pairing.stats().without_odometry, 1);
}

TEST(ScanPairingTest, AWaitingScanHoldsBackTheScansAfterIt) {
  ScanPairing pairing(params(0.05));
  pairing.add_odometry(10.00, pose(1.00), 0.0);
  pairing.add_scan(beams(), 10.01, 0.0);
  pairing.add_scan(beams(), 10.03, 0.0);
  pairing.add_odometry(10.02, pose(1.01), 0.01);  // pairs the first; the second still waits
  LaserScan scan;
  ASSERT_TRUE(pairing.take(scan));
  EXPECT_DOUBLE_EQ(scan.timestamp_s, 10.01);
  EXPECT_NEAR(scan.odometry.x, 1.005, 1e-12);
  EXPECT_FALSE(pairing.take(scan));
  EXPECT_TRUE(pairing.has_waiting());
  pairing.add_odometry(10.04, pose(1.02), 0.02);
  ASSERT_TRUE(pairing.take(scan));
  EXPECT_DOUBLE_EQ(scan.timestamp_s, 10.03);
  EXPECT_NEAR(scan.odometry.x, 1.015, 1e-12);
}

TEST(ScanPairingTest, DropsAScanOlderThanTheBuffer) {
  ScanPairingParams p = params();
  p.odometry.span_s = 0.5;
  ScanPairing pairing(p);
  // 10.0, 10.2, ..., 10.8: the buffer keeps one message at or before 10.8 - 0.5, 10.2.
  for (int i = 0; i <= 4; ++i) pairing.add_odometry(10.0 + 0.2 * i, pose(1.0 + 0.1 * i), 0.0);
  pairing.add_scan(beams(), 10.1, 0.0);  // dropped at once, without waiting
  EXPECT_FALSE(pairing.has_waiting());
  EXPECT_FALSE(pairing.has_ready());
  EXPECT_EQ(pairing.stats().older_than_odometry, 1);
  pairing.add_scan(beams(), 10.3, 0.0);  // inside: between 10.2 (1.1) and 10.4 (1.2)
  LaserScan scan;
  ASSERT_TRUE(pairing.take(scan));
  EXPECT_NEAR(scan.odometry.x, 1.15, 1e-12);
}

TEST(ScanPairingTest, DropsAScanInsideAnOdometryGap) {
  ScanPairing pairing(params());
  pairing.add_odometry(10.0, pose(1.0), 0.0);
  pairing.add_odometry(10.5, pose(1.25), 0.0);  // 0.5 s after: over max_gap_s (0.25 s)
  EXPECT_EQ(pairing.stats().odometry.gaps, 1);
  pairing.add_scan(beams(), 10.3, 0.0);
  EXPECT_FALSE(pairing.has_waiting());
  EXPECT_FALSE(pairing.has_ready());
  EXPECT_EQ(pairing.stats().in_odometry_gap, 1);
}

TEST(ScanPairingTest, DropsLaserStampsAtOrBeforeThePreviousAndKeepsAClockReset) {
  ScanPairing pairing(params());
  two_messages(pairing);
  pairing.add_scan(beams(), 10.01, 0.0);
  pairing.add_scan(beams(), 10.01, 0.0);   // the same stamp
  pairing.add_scan(beams(), 10.005, 0.0);  // earlier, by less than clock_jump_s (1 s)
  EXPECT_EQ(pairing.stats().laser_backwards, 2);
  LaserScan scan;
  ASSERT_TRUE(pairing.take(scan));
  EXPECT_FALSE(pairing.take(scan));
  // 2 s back: the laser's clock was reset; the scan is kept (and is older
  // than the odometry), and the stamps count from it on.
  pairing.add_scan(beams(), 8.0, 0.0);
  EXPECT_EQ(pairing.stats().laser_clock_jumps, 1);
  EXPECT_EQ(pairing.stats().older_than_odometry, 1);
  pairing.add_scan(beams(), 8.5, 0.0);  // after 8.0: not backwards
  EXPECT_EQ(pairing.stats().laser_backwards, 2);
}

TEST(ScanPairingTest, RefusesOdometryGoingBackAndRestartsOnAClockJump) {
  ScanPairing pairing(params());
  two_messages(pairing);
  pairing.add_scan(beams(), 10.03, 0.0);
  EXPECT_EQ(pairing.add_odometry(10.01, pose(9.0), 0.01), OdometryInsert::kBackwards);
  EXPECT_EQ(pairing.stats().odometry.backwards, 1);
  EXPECT_TRUE(pairing.has_waiting());  // nothing else changed
  EXPECT_EQ(pairing.add_odometry(20.0, pose(5.0), 0.02), OdometryInsert::kClockJump);
  EXPECT_EQ(pairing.stats().odometry.clock_jumps, 1);
  // The waiting scan (10.03) is now older than the restarted stream.
  EXPECT_FALSE(pairing.has_waiting());
  EXPECT_EQ(pairing.stats().older_than_odometry, 1);
}

TEST(ScanPairingTest, DropsTheOldestReadyScanWhenMaxPendingAreReady) {
  ScanPairingParams p = params();
  p.max_pending = 2;
  ScanPairing pairing(p);
  pairing.add_odometry(10.00, pose(1.00), 0.0);
  for (double t : {10.005, 10.01, 10.015}) pairing.add_scan(beams(), t, 0.0);
  pairing.add_odometry(10.02, pose(1.01), 0.0);  // pairs all three: room for two
  EXPECT_EQ(pairing.stats().dropped, 1);
  LaserScan scan;
  ASSERT_TRUE(pairing.take(scan));
  EXPECT_DOUBLE_EQ(scan.timestamp_s, 10.01);
  ASSERT_TRUE(pairing.take(scan));
  EXPECT_DOUBLE_EQ(scan.timestamp_s, 10.015);
  EXPECT_FALSE(pairing.take(scan));
}

TEST(ScanPairingTest, AtMostKMaxWaitingScansWait) {
  ScanPairing pairing(params(10.0));
  for (size_t i = 0; i < ScanPairing::kMaxWaitingScans; ++i)
    pairing.add_scan(beams(), 10.0 + 0.01 * static_cast<double>(i), 0.0);
  EXPECT_EQ(pairing.stats().without_odometry, 0);
  pairing.add_scan(beams(), 11.0, 0.0);  // one more: the oldest gives up its wait
  EXPECT_EQ(pairing.stats().without_odometry, 1);
  EXPECT_TRUE(pairing.has_waiting());
}

TEST(ScanPairingTest, RejectsWhatTheFilterWouldRefuseBeforeAndAfterPairing) {
  ScanPairing pairing(params());
  EXPECT_EQ(pairing.last_problem(), nullptr);
  pairing.add_scan(beams(), NAN, 0.0);  // before it waits
  EXPECT_EQ(pairing.rejected(), 1);
  EXPECT_STREQ(pairing.last_problem(), "timestamp is not finite");
  EXPECT_FALSE(pairing.has_waiting());
  pairing.add_odometry(10.00, pose(2e7), 0.0);
  pairing.add_odometry(10.02, pose(2e7), 0.0);
  pairing.add_scan(beams(), 10.01, 0.0);  // after pairing: its odometry is out of bounds
  EXPECT_EQ(pairing.stats().rejected, 2);
  EXPECT_STREQ(pairing.last_problem(), "odometry x or y is beyond 1e7 m");
  EXPECT_FALSE(pairing.has_ready());
}

TEST(ScanPairingTest, LatestPairingTakesTheNewestMessageAtOnce) {
  ScanPairingParams p = params();
  p.pairing = OdometryPairing::kLatest;
  ScanPairing pairing(p);
  pairing.add_scan(beams(), 9.0, 0.0);  // no odometry yet: not usable, without waiting
  EXPECT_EQ(pairing.stats().without_odometry, 1);
  EXPECT_FALSE(pairing.has_waiting());
  two_messages(pairing);
  pairing.add_scan(beams(), 10.0, 0.0);  // at the older message, yet it gets the newest
  LaserScan scan;
  ASSERT_TRUE(pairing.take(scan));
  EXPECT_EQ(scan.odometry.x, 1.01);
  pairing.add_scan(beams(), 10.5, 0.0);  // past the newest: no wait either
  ASSERT_TRUE(pairing.take(scan));
  EXPECT_EQ(scan.odometry.x, 1.01);
}

// The fit's odometry outlives the pairing buffer's span: the updates reported
// at 10.1, 10.2 and 10.3 s need odometry from 9.8 s (10.1 - max_offset_s) to
// 10.6 s, while the pairing buffer keeps only 0.25 s behind the newest. With
// the odometry through 10.62 s both pairs of consecutive updates are summed.
TEST(ScanPairingTest, TheTimeOffsetFitKeepsTheOdometryItStillNeeds) {
  ScanPairingParams p = params();
  p.odometry.span_s = 0.25;
  ScanPairing pairing(p);
  auto x_at = [](double t) { return 0.5 * (t - 9.0); };
  int i = 0;
  for (; 9.0 + 0.02 * i <= 10.32 + 1e-9; ++i) pairing.add_odometry(9.0 + 0.02 * i, pose(x_at(9.0 + 0.02 * i)), 0.0);
  LaserScan scan;
  for (double t : {10.1, 10.2, 10.3}) {
    pairing.add_scan(beams(), t, 0.0);
    ASSERT_TRUE(pairing.take(scan));
    EXPECT_NEAR(scan.odometry.x, x_at(t), 1e-9);
    pairing.report_update(scan.timestamp_s, scan.odometry);
  }
  EXPECT_EQ(pairing.stats().time_offset.pairs, 0u);  // the odometry does not reach 10.3 + 0.3 yet
  for (; 9.0 + 0.02 * i <= 10.62 + 1e-9; ++i) pairing.add_odometry(9.0 + 0.02 * i, pose(x_at(9.0 + 0.02 * i)), 0.0);
  EXPECT_EQ(pairing.stats().time_offset.pairs, 2u);
}

TEST(ScanPairingTest, RefusesParametersOutOfRange) {
  ScanPairingParams p = params();
  p.laser_time_offset_s = 11.0;
  EXPECT_THROW(ScanPairing{p}, std::invalid_argument);
  p = params(-0.1);
  EXPECT_THROW(ScanPairing{p}, std::invalid_argument);
  p = params();
  p.max_pending = 0;
  EXPECT_THROW(ScanPairing{p}, std::invalid_argument);
  p = params();
  p.odometry.max_gap_s = 0.0;
  EXPECT_THROW(ScanPairing{p}, std::invalid_argument);
}

}  // namespace
}  // namespace rbpf
