// OdometryBuffer: interpolation worked out by hand, and what it does with
// queries outside its messages and with streams whose time misbehaves.
#include "core/odometry/odometry_buffer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

namespace rbpf {
namespace {

TEST(OdometryBuffer, InterpolatesBetweenTwoMessagesByTime) {
  OdometryBuffer b;
  b.insert(10.00, {0.0, 0.0, 0.0});
  b.insert(10.02, {0.010, 0.002, 0.020});
  // 10.005 is a quarter of the way: (0.0025, 0.0005, 0.005).
  const OdometryAt q = b.at(10.005);
  ASSERT_EQ(q.lookup, OdometryLookup::kInterpolated);
  EXPECT_NEAR(q.pose.x, 0.0025, 1e-12);
  EXPECT_NEAR(q.pose.y, 0.0005, 1e-12);
  EXPECT_NEAR(q.pose.theta, 0.005, 1e-12);
  // At a message: that message's pose, exactly.
  const OdometryAt at_second = b.at(10.02);
  ASSERT_EQ(at_second.lookup, OdometryLookup::kInterpolated);
  EXPECT_EQ(at_second.pose.x, 0.010);
  EXPECT_EQ(at_second.pose.theta, 0.020);
}

TEST(OdometryBuffer, HeadingTakesTheShorterArcAcrossPi) {
  OdometryBuffer b;
  b.insert(0.0, {0.0, 0.0, 3.1});
  b.insert(0.1, {0.0, 0.0, -3.1});  // 0.0832 rad counter-clockwise, through pi
  const OdometryAt q = b.at(0.05);
  ASSERT_EQ(q.lookup, OdometryLookup::kInterpolated);
  EXPECT_NEAR(std::fabs(q.pose.theta), kPi, 1e-3);  // 3.1 + 0.0416 = 3.1416, not 0
  const OdometryAt quarter = b.at(0.025);
  EXPECT_NEAR(quarter.pose.theta, 3.1 + 0.25 * (2 * kPi - 6.2), 1e-12);
}

TEST(OdometryBuffer, AScanOlderThanEveryMessageIsTooOld) {
  OdometryBuffer b;
  b.insert(5.00, {1.0, 0.0, 0.0});
  b.insert(5.02, {1.01, 0.0, 0.0});
  EXPECT_EQ(b.at(4.999).lookup, OdometryLookup::kTooOld);
  EXPECT_EQ(b.at(std::nan("")).lookup, OdometryLookup::kTooOld);
}

TEST(OdometryBuffer, ExtrapolatesALittleAtTheLastVelocityThenSaysNotYet) {
  OdometryBufferParams p;
  p.max_extrapolation_s = 0.05;
  OdometryBuffer b(p);
  EXPECT_EQ(b.at(1.0).lookup, OdometryLookup::kEmpty);
  b.insert(1.00, {0.0, 0.0, 0.0});
  // One message: held.
  OdometryAt one = b.at(1.01);
  ASSERT_EQ(one.lookup, OdometryLookup::kExtrapolated);
  EXPECT_EQ(one.pose.x, 0.0);
  b.insert(1.02, {0.01, 0.0, 0.01});  // 0.5 m/s, 0.5 rad/s
  // 0.03 s past the newest: 2.5 segments from the first message.
  const OdometryAt q = b.at(1.05);
  ASSERT_EQ(q.lookup, OdometryLookup::kExtrapolated);
  EXPECT_NEAR(q.pose.x, 0.025, 1e-12);
  EXPECT_NEAR(q.pose.theta, 0.025, 1e-12);
  EXPECT_EQ(b.at(1.02 + 0.0501).lookup, OdometryLookup::kNotYet);
}

TEST(OdometryBuffer, NeverInterpolatesAcrossAGap) {
  OdometryBufferParams p;
  p.max_gap_s = 0.25;
  OdometryBuffer b(p);
  b.insert(0.0, {0.0, 0.0, 0.0});
  b.insert(0.02, {0.01, 0.0, 0.0});
  EXPECT_EQ(b.insert(0.52, {0.2, 0.0, 0.0}), OdometryInsert::kAccepted);  // 0.5 s later: a gap
  EXPECT_EQ(b.stats().gaps, 1);
  EXPECT_EQ(b.at(0.3).lookup, OdometryLookup::kInGap);
  EXPECT_EQ(b.at(0.01).lookup, OdometryLookup::kInterpolated);
  // Nor extrapolates from the segment across it: the newest is held.
  const OdometryAt q = b.at(0.53);
  ASSERT_EQ(q.lookup, OdometryLookup::kExtrapolated);
  EXPECT_EQ(q.pose.x, 0.2);
}

TEST(OdometryBuffer, RefusesMessagesThatGoBackInTime) {
  OdometryBuffer b;
  b.insert(2.00, {0.0, 0.0, 0.0});
  b.insert(2.02, {0.01, 0.0, 0.0});
  EXPECT_EQ(b.insert(2.01, {5.0, 5.0, 0.0}), OdometryInsert::kBackwards);
  EXPECT_EQ(b.insert(2.02, {5.0, 5.0, 0.0}), OdometryInsert::kBackwards);  // a repeat
  EXPECT_EQ(b.stats().backwards, 2);
  EXPECT_EQ(b.size(), 2u);
  EXPECT_NEAR(b.at(2.01).pose.x, 0.005, 1e-12);  // the refused message changed nothing
}

TEST(OdometryBuffer, AClockJumpRestartsTheStream) {
  OdometryBufferParams p;
  p.clock_jump_s = 1.0;
  OdometryBuffer b(p);
  b.insert(100.00, {0.0, 0.0, 0.0});
  b.insert(100.02, {0.01, 0.0, 0.0});
  EXPECT_EQ(b.insert(3.00, {7.0, 0.0, 0.0}), OdometryInsert::kClockJump);  // the clock went back 97 s
  EXPECT_EQ(b.stats().clock_jumps, 1);
  EXPECT_EQ(b.size(), 1u);
  EXPECT_EQ(b.at(100.01).lookup, OdometryLookup::kNotYet);  // the old stream is gone
  EXPECT_EQ(b.insert(10.00, {8.0, 0.0, 0.0}), OdometryInsert::kClockJump);  // and forward 7 s
  EXPECT_EQ(b.stats().clock_jumps, 2);
  EXPECT_EQ(b.stats().gaps, 1);
  EXPECT_EQ(b.at(3.0).lookup, OdometryLookup::kTooOld);
}

TEST(OdometryBuffer, KeepsOnlyItsSpan) {
  OdometryBufferParams p;
  p.span_s = 1.0;
  OdometryBuffer b(p);
  for (int i = 0; i <= 150; ++i) b.insert(i * 0.02, {i * 0.01, 0.0, 0.0});  // 3 s at 50 Hz
  EXPECT_GE(b.oldest_s(), b.newest_s() - 1.0 - 0.02 - 1e-9);
  EXPECT_LE(b.oldest_s(), b.newest_s() - 1.0 + 1e-9);
  EXPECT_EQ(b.at(b.newest_s() - 1.0).lookup, OdometryLookup::kInterpolated);
  EXPECT_EQ(b.at(0.5).lookup, OdometryLookup::kTooOld);
}

TEST(OdometryBuffer, ForgetsOnlyWhatNoLaterQueryNeeds) {
  OdometryBufferParams p;
  p.span_s = 1e9;  // trimmed by the caller
  OdometryBuffer b(p);
  for (int i = 0; i <= 10; ++i) b.insert(i * 0.1, {i * 0.1, 0.0, 0.0});
  b.forget_before(0.45);
  EXPECT_NEAR(b.oldest_s(), 0.4, 1e-12);  // 0.45 still lies between 0.4 and 0.5
  EXPECT_EQ(b.at(0.45).lookup, OdometryLookup::kInterpolated);
  EXPECT_EQ(b.at(0.35).lookup, OdometryLookup::kTooOld);
  b.forget_before(100.0);
  EXPECT_EQ(b.size(), 2u);  // the last segment stays, for extrapolation
  for (int i = 11; i <= 20; ++i) b.insert(i * 0.1, {i * 0.1, 0.0, 0.0});
  b.keep_newest(3);
  EXPECT_EQ(b.size(), 3u);
  EXPECT_NEAR(b.oldest_s(), 1.8, 1e-12);
}

TEST(OdometryBuffer, RejectsUnusableParameters) {
  OdometryBufferParams gap_over_jump;
  gap_over_jump.max_gap_s = 2.0;
  gap_over_jump.clock_jump_s = 1.0;
  EXPECT_THROW(OdometryBuffer{gap_over_jump}, std::invalid_argument);
  OdometryBufferParams negative;
  negative.max_extrapolation_s = -0.1;
  EXPECT_THROW(OdometryBuffer{negative}, std::invalid_argument);
  OdometryBufferParams nan;
  nan.span_s = std::nan("");
  EXPECT_THROW(OdometryBuffer{nan}, std::invalid_argument);
}

}  // namespace
}  // namespace rbpf
