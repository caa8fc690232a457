// TimeOffsetFit on a synthetic robot whose speed and turn rate keep changing:
// the "matches" are the odometry of a moment `offset` later than the scan's
// paired time, which is what a filter matching perfectly would report when the
// laser's stamps are `offset` early.
#include "core/odometry/time_offset_fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace rbpf {
namespace {

// The robot integrated every millisecond: 0.3 +- 0.2 m/s, turning at up to 0.5 rad/s.
struct SyntheticRun {
  static constexpr double kDt = 0.001;
  std::vector<Pose2> poses;  // poses[i] at i * kDt
  explicit SyntheticRun(double duration_s) {
    Pose2 p;
    const int n = static_cast<int>(duration_s / kDt);
    for (int i = 0; i <= n; ++i) {
      poses.push_back(p);
      const double t = i * kDt;
      const double v = 0.3 + 0.2 * std::sin(0.7 * t), w = 0.5 * std::sin(0.4 * t + 0.3 * std::sin(1.3 * t));
      p = compose(p, {v * kDt, 0.0, w * kDt});
    }
  }
  const Pose2& at_ms(int ms) const { return poses[static_cast<size_t>(ms)]; }
};

// Feeds 50 Hz odometry (phase 3 ms) and an update every 400 ms whose match is
// the pose offset_ms later, then the estimate.
TimeOffsetEstimate fit_run(int offset_ms, const TimeOffsetFitParams& params = {}) {
  const SyntheticRun run(62.0);
  OdometryBuffer odometry;
  TimeOffsetFit fit(params);
  int next_update_ms = 1000;
  for (int ms = 3; ms <= 61000; ms += 20) {
    odometry.insert(ms * 1e-3, run.at_ms(ms));
    while (next_update_ms <= ms && next_update_ms + offset_ms <= 61000) {
      fit.add_update(next_update_ms * 1e-3, run.at_ms(next_update_ms + offset_ms));
      next_update_ms += 400;
    }
    fit.evaluate(odometry);
  }
  return fit.estimate();
}

TEST(TimeOffsetFit, FindsTheOffsetOfTheMatches) {
  for (int offset_ms : {0, 100, -70}) {
    const TimeOffsetEstimate e = fit_run(offset_ms);
    ASSERT_TRUE(e.valid) << offset_ms;
    EXPECT_GT(e.pairs, 100u);
    EXPECT_NEAR(e.offset_s, offset_ms * 1e-3, 0.003) << offset_ms;
  }
}

TEST(TimeOffsetFit, GivesNoEstimateBeyondItsGrid) {
  TimeOffsetFitParams p;
  p.max_offset_s = 0.1;
  EXPECT_FALSE(fit_run(200, p).valid);  // the least e(d) sits at the grid's edge
  EXPECT_TRUE(fit_run(50, p).valid);
}

TEST(TimeOffsetFit, WaitsForEnoughPairs) {
  TimeOffsetFitParams p;
  p.min_pairs = 100000;
  const TimeOffsetEstimate e = fit_run(0, p);
  EXPECT_FALSE(e.valid);
  EXPECT_GT(e.pairs, 0u);
}

TEST(TimeOffsetFit, AnUpdateTheOdometryDoesNotCoverBreaksTheChain) {
  OdometryBuffer odometry;
  TimeOffsetFit fit;
  for (int i = 0; i <= 100; ++i) odometry.insert(10.0 + i * 0.02, {i * 0.01, 0.0, 0.0});
  fit.add_update(5.0, {});  // long before the buffer: skipped
  fit.add_update(10.5, {0.25, 0.0, 0.0});
  fit.add_update(11.0, {0.5, 0.0, 0.0});
  fit.add_update(11.9, {0.95, 0.0, 0.0});  // 11.9 + 0.3 is past the newest (12.0): waits
  fit.evaluate(odometry);
  EXPECT_EQ(fit.estimate().pairs, 1u);
  EXPECT_EQ(fit.waiting(), 1u);
}

TEST(TimeOffsetFit, StartsAgainAfterTheClockGoesBack) {
  OdometryBufferParams p;
  p.clock_jump_s = 1.0;
  OdometryBuffer odometry(p);
  TimeOffsetFit fit;
  const auto feed = [&](double t0) {  // 3 s of 50 Hz odometry, an update every 0.5 s
    for (int i = 0; i <= 150; ++i) {
      const double t = t0 + i * 0.02;
      odometry.insert(t, {i * 0.01, 0.0, 0.0});
      if (i % 25 == 0) fit.add_update(t, {i * 0.01, 0.0, 0.0});
      fit.evaluate(odometry);
    }
  };
  feed(100.0);
  const size_t before = fit.estimate().pairs;
  EXPECT_GE(before, 4u);
  feed(10.0);  // 93 s back: the stream and the fit start again, and go on pairing
  EXPECT_GE(fit.estimate().pairs, before + 4u);
  EXPECT_EQ(odometry.stats().clock_jumps, 1);
}

TEST(TimeOffsetFit, RejectsUnusableParameters) {
  TimeOffsetFitParams p;
  p.step_s = 0.0;
  EXPECT_THROW(TimeOffsetFit{p}, std::invalid_argument);
  p = {};
  p.max_offset_s = 20.0;
  EXPECT_THROW(TimeOffsetFit{p}, std::invalid_argument);
  p = {};
  p.step_s = 1e-300;  // a grid of 1e299 candidates
  EXPECT_THROW(TimeOffsetFit{p}, std::invalid_argument);
}

}  // namespace
}  // namespace rbpf
