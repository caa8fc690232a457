// MotionModel: the odometry increment δ = odom_prev⁻¹ ⊕ odom_now applied to the
// pose, noise-free when the noise parameters or the motion are zero, and with
// the documented standard deviations otherwise:
//   σx = srr|δx| + str|δθ| + 0.3 srr|δy|,  σy = srr|δy| + str|δθ| + 0.3 srr|δx|,
//   σθ = stt|δθ| + srt|δxy|.
#include "core/filter/motion_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/common/pose.h"
#include "core/common/random_stream.h"

namespace rbpf {
namespace {

struct Moments {
  double mean_x = 0, mean_y = 0, mean_t = 0;
  double std_x = 0, std_y = 0, std_t = 0;
};

// Draws `n` samples, each from its own stream step, as the filter does (one
// stream per particle and scan).
Moments sample_moments(const MotionModel& model, const Pose2& pose, const Pose2& odom_prev,
                       const Pose2& odom_now, int n) {
  double sx = 0, sy = 0, st = 0, sxx = 0, syy = 0, stt = 0;
  for (int i = 0; i < n; ++i) {
    RandomStream rng(11, 0, static_cast<uint64_t>(i));
    const Pose2 s = model.sample(pose, odom_prev, odom_now, rng);
    sx += s.x;
    sy += s.y;
    st += s.theta;
    sxx += s.x * s.x;
    syy += s.y * s.y;
    stt += s.theta * s.theta;
  }
  Moments m;
  m.mean_x = sx / n;
  m.mean_y = sy / n;
  m.mean_t = st / n;
  m.std_x = std::sqrt(sxx / n - m.mean_x * m.mean_x);
  m.std_y = std::sqrt(syy / n - m.mean_y * m.mean_y);
  m.std_t = std::sqrt(stt / n - m.mean_t * m.mean_t);
  return m;
}

TEST(MotionModelTest, ZeroNoiseAppliesTheOdometryIncrementExactly) {
  const MotionModel model(MotionNoise{0.0, 0.0, 0.0, 0.0});
  // By hand: the robot is at (1, 1) facing +y; odometry says it drove 1 m
  // forward (from (0,0,0) to (1,0,0)), so it ends at (1, 2) facing +y.
  RandomStream rng(1, 2, 3);
  const Pose2 s = model.sample({1.0, 1.0, kPi / 2}, {0.0, 0.0, 0.0}, {1.0, 0.0, 0.0}, rng);
  EXPECT_NEAR(1.0, s.x, 1e-12);
  EXPECT_NEAR(2.0, s.y, 1e-12);
  EXPECT_NEAR(kPi / 2, s.theta, 1e-12);

  // In general, exactly pose ⊕ (odom_prev⁻¹ ⊕ odom_now), for any key.
  const Pose2 pose{-3.0, 0.5, 2.5}, prev{10.0, -2.0, -0.7}, now{10.4, -1.7, 0.9};
  for (uint64_t step = 0; step < 20; ++step) {
    RandomStream r(5, 6, step);
    const Pose2 got = model.sample(pose, prev, now, r);
    const Pose2 want = compose(pose, between(prev, now));
    EXPECT_EQ(want.x, got.x);
    EXPECT_EQ(want.y, got.y);
    EXPECT_EQ(want.theta, got.theta);
  }
}

TEST(MotionModelTest, ZeroMotionAddsNoNoise) {
  // Default (non-zero) noise, but odometry did not change: every σ term is
  // |δ|-weighted and so 0; the sample is the pose itself and the stream is not
  // touched (gaussian(0) draws nothing).
  const MotionModel model(MotionNoise{});
  const Pose2 pose{2.0, -1.0, 0.4}, odom{7.0, 3.0, -1.2};
  for (uint64_t step = 0; step < 20; ++step) {
    RandomStream rng(3, 4, step), fresh(3, 4, step);
    const Pose2 s = model.sample(pose, odom, odom, rng);
    EXPECT_EQ(pose.x, s.x);
    EXPECT_EQ(pose.y, s.y);
    EXPECT_EQ(pose.theta, s.theta);
    EXPECT_EQ(fresh.next_u64(), rng.next_u64());
  }
}

TEST(MotionModelTest, ForwardMotionNoiseMatchesTheModel) {
  // Pure 1 m forward: δ = (1, 0, 0), so σx = srr, σy = 0.3 srr, σθ = srt; str
  // and stt multiply |δθ| = 0 and must not contribute.
  const double srr = 0.1, srt = 0.2;
  const MotionModel model(MotionNoise{srr, srt, 0.5, 0.5});
  constexpr int kN = 40000;
  const Moments m = sample_moments(model, {0, 0, 0}, {0, 0, 0}, {1.0, 0, 0}, kN);
  // Standard error of a std estimate: σ / sqrt(2 kN) = 0.35 % of σ; 3 % is > 8 sigma.
  EXPECT_NEAR(srr * 1.0, m.std_x, 0.03 * srr);
  EXPECT_NEAR(0.3 * srr * 1.0, m.std_y, 0.03 * 0.3 * srr);
  EXPECT_NEAR(srt * 1.0, m.std_t, 0.03 * srt);
  // Unbiased: means within 5 standard errors (σ / sqrt(kN)) of (1, 0, 0).
  EXPECT_NEAR(1.0, m.mean_x, 5 * srr / std::sqrt(kN));
  EXPECT_NEAR(0.0, m.mean_y, 5 * 0.3 * srr / std::sqrt(kN));
  EXPECT_NEAR(0.0, m.mean_t, 5 * srt / std::sqrt(kN));
}

TEST(MotionModelTest, NoiseIsInTheRobotFrame) {
  // Same 1 m forward increment, but the odometry frame is translated and the
  // particle faces +y: forward noise (σx = srr) must now show up on world y and
  // the lateral noise (σy = 0.3 srr) on world x.
  const double srr = 0.1, srt = 0.2;
  const MotionModel model(MotionNoise{srr, srt, 0.0, 0.0});
  constexpr int kN = 40000;
  const Moments m =
      sample_moments(model, {0, 0, kPi / 2}, {5.0, 5.0, 0.0}, {6.0, 5.0, 0.0}, kN);
  EXPECT_NEAR(0.0, m.mean_x, 5 * 0.3 * srr / std::sqrt(kN));
  EXPECT_NEAR(1.0, m.mean_y, 5 * srr / std::sqrt(kN));
  EXPECT_NEAR(0.3 * srr, m.std_x, 0.03 * 0.3 * srr);
  EXPECT_NEAR(srr, m.std_y, 0.03 * srr);
  EXPECT_NEAR(kPi / 2, m.mean_t, 5 * srt / std::sqrt(kN));
  EXPECT_NEAR(srt, m.std_t, 0.03 * srt);
}

TEST(MotionModelTest, RotationNoiseMatchesTheModel) {
  // Turning 0.5 rad on the spot: σx = σy = str * 0.5, σθ = stt * 0.5; srr and
  // srt multiply the zero translation.
  const double str = 0.1, stt = 0.2;
  const MotionModel model(MotionNoise{0.3, 0.3, str, stt});
  constexpr int kN = 40000;
  const Moments m = sample_moments(model, {0, 0, 0}, {0, 0, 0}, {0, 0, 0.5}, kN);
  EXPECT_NEAR(0.5 * str, m.std_x, 0.03 * 0.5 * str);
  EXPECT_NEAR(0.5 * str, m.std_y, 0.03 * 0.5 * str);
  EXPECT_NEAR(0.5 * stt, m.std_t, 0.03 * 0.5 * stt);
  EXPECT_NEAR(0.0, m.mean_x, 5 * 0.5 * str / std::sqrt(kN));
  EXPECT_NEAR(0.0, m.mean_y, 5 * 0.5 * str / std::sqrt(kN));
  EXPECT_NEAR(0.5, m.mean_t, 5 * 0.5 * stt / std::sqrt(kN));
}

TEST(MotionModelTest, SameStreamSameSample) {
  const MotionModel model(MotionNoise{});
  RandomStream a(8, 1, 4), b(8, 1, 4), c(8, 2, 4);
  const Pose2 sa = model.sample({0, 0, 0}, {0, 0, 0}, {0.5, 0.1, 0.2}, a);
  const Pose2 sb = model.sample({0, 0, 0}, {0, 0, 0}, {0.5, 0.1, 0.2}, b);
  const Pose2 sc = model.sample({0, 0, 0}, {0, 0, 0}, {0.5, 0.1, 0.2}, c);
  EXPECT_EQ(sa.x, sb.x);
  EXPECT_EQ(sa.y, sb.y);
  EXPECT_EQ(sa.theta, sb.theta);
  EXPECT_NE(sa.x, sc.x);  // another particle's stream gives another sample
}

}  // namespace
}  // namespace rbpf
