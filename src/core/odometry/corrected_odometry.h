// CorrectedOdometry: the robot's pose in the map frame at the odometry's rate.
//
// The filter corrects the pose only at its updates (every linear_update_m or
// angular_update_rad); a navigation stack wants it with every odometry
// message. At update k the filter's pose x_k of a scan whose odometry was o_k
// gives the correction T = x_k ⊕ o_k⁻¹ (the map frame's pose of the odometry
// frame, ROS's map -> odom). Each later odometry pose o is then placed at
// T ⊕ o = x_k ⊕ δ, δ = o_k⁻¹ ⊕ o the odometry increment since the update.
// Its covariance propagates the update's (the spread of the particle set)
// through the composition and adds the motion model's (motion_model.h) for δ,
// rotated from the robot frame at x_k into the map frame:
//   Σ = J_x Σ_k J_xᵀ + J_δ diag(σx², σy², σθ²) J_δᵀ,
//   J_x = [1 0 -sin θ_k δx - cos θ_k δy; 0 1 cos θ_k δx - sin θ_k δy; 0 0 1],
//   J_δ = diag(R(θ_k), 1).
#pragma once

#include <array>
#include <vector>

#include "core/filter/motion_model.h"
#include "core/common/pose.h"

namespace rbpf {

struct Particle;

// Row-major 3x3 over (x m, y m, θ rad).
using PoseCovariance = std::array<double, 9>;

struct PoseWithCovariance {
  Pose2 pose;
  PoseCovariance covariance{};
};

// The weighted spread of the particles' poses around their weighted mean
// (the heading's mean taken on the circle); `weights` sum to 1.
PoseCovariance particle_covariance(const std::vector<Particle>& particles, const std::vector<double>& weights);

class CorrectedOdometry {
 public:
  explicit CorrectedOdometry(const MotionNoise& noise) : model_(noise) {}

  // At a filter update: its number, the filter's pose and its covariance, and
  // the odometry the update's scan was paired with.
  void set_correction(int update, const PoseWithCovariance& map_pose, const Pose2& odometry);
  bool has_correction() const { return update_ > 0; }
  void clear() { update_ = 0; }  // no correction until the next set_correction()
  int update() const { return update_; }  // 0 before the first

  // `odometry` in the map frame (has_correction() first).
  PoseWithCovariance at(const Pose2& odometry) const;

 private:
  MotionModel model_;
  int update_ = 0;
  PoseWithCovariance at_update_;
  Pose2 odometry_at_update_;
};

}  // namespace rbpf
