// CorrectedOdometry and particle_covariance, worked out by hand.
#include "core/odometry/corrected_odometry.h"

#include <gtest/gtest.h>

#include <cmath>

#include "core/filter/particle.h"

namespace rbpf {
namespace {

TEST(CorrectedOdometry, MovesEachOdometryPoseByTheLatestCorrection) {
  CorrectedOdometry c(MotionNoise{});  // srr 0.1, srt 0.2, str 0.1, stt 0.2
  EXPECT_FALSE(c.has_correction());
  // At update 3 the filter put the robot at (1, 2) facing +y while odometry read (10, 0, 0).
  PoseWithCovariance at_update;
  at_update.pose = {1.0, 2.0, kPi / 2};
  at_update.covariance = {0.01, 0, 0, 0, 0.02, 0, 0, 0, 0.001};
  c.set_correction(3, at_update, {10.0, 0.0, 0.0});
  ASSERT_TRUE(c.has_correction());
  EXPECT_EQ(c.update(), 3);
  // At the update's own odometry: the update's pose and covariance.
  const PoseWithCovariance same = c.at({10.0, 0.0, 0.0});
  EXPECT_NEAR(same.pose.x, 1.0, 1e-12);
  EXPECT_NEAR(same.pose.y, 2.0, 1e-12);
  EXPECT_NEAR(same.covariance[0], 0.01, 1e-12);
  EXPECT_NEAR(same.covariance[8], 0.001, 1e-12);
  // One metre ahead on odometry is one metre along +y in the map.
  const PoseWithCovariance ahead = c.at({11.0, 0.0, 0.0});
  EXPECT_NEAR(ahead.pose.x, 1.0, 1e-12);
  EXPECT_NEAR(ahead.pose.y, 3.0, 1e-12);
  EXPECT_NEAR(ahead.pose.theta, kPi / 2, 1e-12);
  // δ = (1, 0, 0): σx = srr = 0.1 along the robot's x (the map's y),
  // σy = 0.3 srr = 0.03 across it (the map's x), σθ = srt = 0.2. And the
  // heading's 0.001 at the update swings the 1 m lever: J_x's x-θ entry is
  // -sin(pi/2) * 1 = -1, adding 0.001 to the map's x and -0.001 to x-θ.
  EXPECT_NEAR(ahead.covariance[0], 0.01 + 0.03 * 0.03 + 0.001, 1e-12);
  EXPECT_NEAR(ahead.covariance[4], 0.02 + 0.1 * 0.1, 1e-12);
  EXPECT_NEAR(ahead.covariance[1], 0.0, 1e-12);
  EXPECT_NEAR(ahead.covariance[2], -0.001, 1e-12);
  EXPECT_NEAR(ahead.covariance[6], -0.001, 1e-12);
  EXPECT_NEAR(ahead.covariance[8], 0.001 + 0.2 * 0.2, 1e-12);
  // A turn in place: the heading moves, the position does not.
  const PoseWithCovariance turned = c.at({10.0, 0.0, 0.5});
  EXPECT_NEAR(turned.pose.x, 1.0, 1e-12);
  EXPECT_NEAR(turned.pose.theta, kPi / 2 + 0.5, 1e-12);
  EXPECT_NEAR(turned.covariance[8], 0.001 + (0.2 * 0.5) * (0.2 * 0.5), 1e-12);
}

TEST(CorrectedOdometry, ParticleCovarianceIsTheWeightedSpread) {
  std::vector<Particle> ps;
  for (int i = 0; i < 2; ++i) ps.emplace_back(0.05, nullptr, nullptr);
  ps[0].pose = {0.0, 1.0, kPi - 0.1};
  ps[1].pose = {2.0, 1.0, -kPi + 0.1};  // headings 0.2 rad apart, across pi
  const PoseCovariance cov = particle_covariance(ps, {0.5, 0.5});
  EXPECT_NEAR(cov[0], 1.0, 1e-12);  // x: 0 and 2 around 1
  EXPECT_NEAR(cov[4], 0.0, 1e-12);
  EXPECT_NEAR(cov[8], 0.01, 1e-12);  // +-0.1 around pi, not +-3.04 around 0
  EXPECT_NEAR(cov[2], 0.1, 1e-12);   // x and heading: ((-1)(-0.1) + (1)(0.1)) / 2
}

}  // namespace
}  // namespace rbpf
