#include "core/filter/motion_model.h"

#include <cmath>

namespace rbpf {

MotionSigma MotionModel::sigma(const Pose2& d) const {
  const double sxy = 0.3 * noise_.srr;
  const double ax = std::fabs(d.x), ay = std::fabs(d.y), at = std::fabs(d.theta);
  return {noise_.srr * ax + noise_.str * at + sxy * ay, noise_.srr * ay + noise_.str * at + sxy * ax,
          noise_.stt * at + noise_.srt * std::hypot(d.x, d.y)};
}

Pose2 MotionModel::sample(const Pose2& pose, const Pose2& odom_prev, const Pose2& odom_now,
                          RandomStream& rng) const {
  const Pose2 d = between(odom_prev, odom_now);
  const MotionSigma sd = sigma(d);
  Pose2 noisy = d;
  noisy.x += rng.gaussian(sd.x);
  noisy.y += rng.gaussian(sd.y);
  noisy.theta = normalize_angle(noisy.theta + rng.gaussian(sd.theta));
  return compose(pose, noisy);
}

}  // namespace rbpf
