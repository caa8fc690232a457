// MotionModel: the odometry motion model p(x_t | x_{t-1}, u_t) that GMapping
// samples from (Grisetti et al. 2007: the prior of the proposal).
//
// u_t is the odometry increment δ = odom_prev⁻¹ ⊕ odom_now (in the robot frame).
// A sample perturbs δ with zero-mean Gaussian noise whose standard deviations
// grow with the motion:
//   σx = srr |δx| + str |δθ| + sxy |δy|
//   σy = srr |δy| + str |δθ| + sxy |δx|,     sxy = 0.3 srr
//   σθ = stt |δθ| + srt |δxy|
// and returns x_{t-1} ⊕ δ̃.
#pragma once

#include "core/filter/motion_noise.h"
#include "core/common/pose.h"
#include "core/common/random_stream.h"

namespace rbpf {


// The standard deviations of a sample's noise (the formula above).
struct MotionSigma {
  double x = 0.0, y = 0.0, theta = 0.0;
};

class MotionModel {
 public:
  explicit MotionModel(const MotionNoise& noise) : noise_(noise) {}

  // σx, σy, σθ for the odometry increment δ (robot frame): the one place
  // the formula lives (sample() and the improved proposal's prior use it).
  MotionSigma sigma(const Pose2& increment) const;

  Pose2 sample(const Pose2& pose, const Pose2& odom_prev, const Pose2& odom_now,
               RandomStream& rng) const;

 private:
  MotionNoise noise_;
};

}  // namespace rbpf
