// Pose2 algebra: compose (a ⊕ b), inverse (a⁻¹), between (a⁻¹ ⊕ b) on values
// worked out by hand, their identities, and normalize_angle's range (-pi, pi].
#include "core/common/pose.h"

#include <gtest/gtest.h>

#include <cmath>

namespace rbpf {
namespace {

constexpr double kEps = 1e-12;

void expect_pose_near(const Pose2& expected, const Pose2& actual, double eps = kEps) {
  EXPECT_NEAR(expected.x, actual.x, eps);
  EXPECT_NEAR(expected.y, actual.y, eps);
  // Angles compare on the circle: pi - 1e-16 and -pi + 1e-16 are neighbours.
  EXPECT_NEAR(0.0, normalize_angle(expected.theta - actual.theta), eps)
      << "theta " << expected.theta << " vs " << actual.theta;
}

TEST(PoseTest, ComposeByHand) {
  // Facing +y at (1, 0), one metre forward ends at (1, 1), still facing +y.
  expect_pose_near({1.0, 1.0, kPi / 2}, compose({1.0, 0.0, kPi / 2}, {1.0, 0.0, 0.0}));
  // Facing +y at (1, 0), one metre to the left (+y of the robot) is -x of the world.
  expect_pose_near({0.0, 0.0, kPi / 2}, compose({1.0, 0.0, kPi / 2}, {0.0, 1.0, 0.0}));
  // Rotations add: pi/2 + pi/2 = pi, at the same place.
  expect_pose_near({2.0, 3.0, kPi}, compose({2.0, 3.0, kPi / 2}, {0.0, 0.0, kPi / 2}));
  // Heading 3pi/4 + 3pi/4 = 3pi/2, which normalises to -pi/2.
  expect_pose_near({0.0, 0.0, -kPi / 2}, compose({0.0, 0.0, 3 * kPi / 4}, {0.0, 0.0, 3 * kPi / 4}));
  // Facing -x at (1, 2): (2, 1) in the robot frame is (1 - 2, 2 - 1) in the world.
  expect_pose_near({-1.0, 1.0, kPi}, compose({1.0, 2.0, kPi}, {2.0, 1.0, 0.0}));
}

TEST(PoseTest, InverseByHand) {
  // A robot at (1, 2) facing +y sees the world origin 2 m behind it and 1 m to
  // its left: (forward, left) = (-2, +1), heading -pi/2.
  expect_pose_near({-2.0, 1.0, -kPi / 2}, inverse({1.0, 2.0, kPi / 2}));
  // A pure translation inverts to its negation.
  expect_pose_near({-3.0, 4.0, 0.0}, inverse({3.0, -4.0, 0.0}));
  // A heading of pi inverts to -pi, which normalises back to pi.
  expect_pose_near({1.0, 0.0, kPi}, inverse({1.0, 0.0, kPi}));
  EXPECT_EQ(kPi, inverse({1.0, 0.0, kPi}).theta);
}

TEST(PoseTest, BetweenByHand) {
  // b is 1 m straight ahead of a (a faces +y), turned by a further pi/2.
  expect_pose_near({1.0, 0.0, kPi / 2}, between({1.0, 1.0, kPi / 2}, {1.0, 2.0, kPi}));
  // b is 1 m to the right of a (a faces +x): (0, -1) in a's frame.
  expect_pose_near({0.0, -1.0, 0.0}, between({5.0, 5.0, 0.0}, {5.0, 4.0, 0.0}));
  // Heading difference wraps: from 3pi/4 to -3pi/4 is +pi/2, not -3pi/2.
  expect_pose_near({0.0, 0.0, kPi / 2}, between({0.0, 0.0, 3 * kPi / 4}, {0.0, 0.0, -3 * kPi / 4}));
}

TEST(PoseTest, Identities) {
  const Pose2 poses[] = {{1.0, 2.0, 0.3}, {-4.5, 0.25, -2.9}, {0.0, 0.0, kPi}, {10.0, -7.0, 1.5}};
  const Pose2 identity{0.0, 0.0, 0.0};
  for (const Pose2& a : poses) {
    expect_pose_near(identity, compose(a, inverse(a)));
    expect_pose_near(identity, compose(inverse(a), a));
    expect_pose_near(a, compose(a, identity));
    expect_pose_near(a, compose(identity, a));
    expect_pose_near(a, inverse(inverse(a)));
    expect_pose_near(identity, between(a, a));
    for (const Pose2& b : poses) {
      // between(a, b) = a⁻¹ ⊕ b, and a ⊕ between(a, b) = b.
      expect_pose_near(compose(inverse(a), b), between(a, b));
      expect_pose_near(b, compose(a, between(a, b)));
      for (const Pose2& c : poses)  // associativity
        expect_pose_near(compose(compose(a, b), c), compose(a, compose(b, c)), 1e-11);
    }
  }
}

TEST(PoseTest, NormalizeAngleEdgeCases) {
  // pi is inside (-pi, pi]; -pi is not and maps to pi.
  EXPECT_EQ(kPi, normalize_angle(kPi));
  EXPECT_EQ(kPi, normalize_angle(-kPi));
  // 3pi and -3pi are the same direction as pi.
  EXPECT_NEAR(kPi, normalize_angle(3 * kPi), 1e-15);
  EXPECT_NEAR(kPi, normalize_angle(-3 * kPi), 1e-15);
  EXPECT_EQ(0.0, normalize_angle(0.0));
  EXPECT_NEAR(0.0, normalize_angle(2 * kPi), 1e-15);
  EXPECT_NEAR(0.0, normalize_angle(-2 * kPi), 1e-15);
  EXPECT_NEAR(kPi / 2, normalize_angle(kPi / 2 + 4 * kPi), 1e-14);
  EXPECT_NEAR(-kPi / 2, normalize_angle(3 * kPi / 2), 1e-15);
  EXPECT_NEAR(kPi / 2, normalize_angle(-3 * kPi / 2), 1e-15);
  // Just past pi wraps to just above -pi.
  EXPECT_NEAR(-kPi + 1e-9, normalize_angle(kPi + 1e-9), 1e-15);
  EXPECT_NEAR(kPi - 1e-9, normalize_angle(-kPi - 1e-9), 1e-15);
  // Values already in range are returned unchanged.
  EXPECT_EQ(1.25, normalize_angle(1.25));
  EXPECT_EQ(-3.0, normalize_angle(-3.0));
}

TEST(PoseTest, NormalizeAngleRangeSweep) {
  // Every output is in (-pi, pi] and differs from the input by a multiple of 2pi.
  for (int i = -2000; i <= 2000; ++i) {
    const double a = i * 0.01 * kPi;  // -20pi .. 20pi
    const double n = normalize_angle(a);
    ASSERT_GT(n, -kPi) << a;
    ASSERT_LE(n, kPi) << a;
    const double turns = (a - n) / (2 * kPi);
    ASSERT_NEAR(std::round(turns), turns, 1e-9) << a;
  }
}

}  // namespace
}  // namespace rbpf
