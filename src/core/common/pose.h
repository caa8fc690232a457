// Pose2: a rigid motion in the plane, the x_t of Grisetti et al. (2007).
//
// Conventions: metres and radians, theta normalised to (-pi, pi].
// compose(a, b) is a ⊕ b (b expressed in a's frame, then mapped to the world);
// between(a, b) is a⁻¹ ⊕ b (b seen from a). These are the "absoluteSum" and
// "absoluteDifference" operators of the odometry motion model.
#pragma once

#include <cmath>

namespace rbpf {

constexpr double kPi = 3.14159265358979323846;

// Maps any finite angle into (-pi, pi].
inline double normalize_angle(double a) {
  a = std::fmod(a, 2.0 * kPi);
  if (a <= -kPi) a += 2.0 * kPi;
  if (a > kPi) a -= 2.0 * kPi;
  return a;
}

struct Pose2 {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;
};

// A pose at a time, the unit of trajectories.
struct TimedPose {
  double timestamp_s = 0.0;
  Pose2 pose;
};

// a ⊕ b
inline Pose2 compose(const Pose2& a, const Pose2& b) {
  const double c = std::cos(a.theta), s = std::sin(a.theta);
  return {a.x + c * b.x - s * b.y, a.y + s * b.x + c * b.y,
          normalize_angle(a.theta + b.theta)};
}

// a⁻¹
inline Pose2 inverse(const Pose2& a) {
  const double c = std::cos(a.theta), s = std::sin(a.theta);
  return {-c * a.x - s * a.y, s * a.x - c * a.y, normalize_angle(-a.theta)};
}

// a⁻¹ ⊕ b: where b is, seen from a.
inline Pose2 between(const Pose2& a, const Pose2& b) {
  const double c = std::cos(a.theta), s = std::sin(a.theta);
  const double dx = b.x - a.x, dy = b.y - a.y;
  return {c * dx + s * dy, -s * dx + c * dy, normalize_angle(b.theta - a.theta)};
}

// The pose a fraction f of the way from a to b (f outside [0, 1]
// extrapolates): x, y linearly, the heading along the shorter arc.
inline Pose2 interpolate_pose(const Pose2& a, const Pose2& b, double f) {
  return {a.x + f * (b.x - a.x), a.y + f * (b.y - a.y),
          normalize_angle(a.theta + f * normalize_angle(b.theta - a.theta))};
}

}  // namespace rbpf
