#include "core/odometry/corrected_odometry.h"

#include <cmath>

#include "core/filter/particle.h"

namespace rbpf {

PoseCovariance particle_covariance(const std::vector<Particle>& ps, const std::vector<double>& w) {
  double mx = 0, my = 0, ms = 0, mc = 0;
  for (size_t i = 0; i < ps.size(); ++i) {
    mx += w[i] * ps[i].pose.x;
    my += w[i] * ps[i].pose.y;
    ms += w[i] * std::sin(ps[i].pose.theta);
    mc += w[i] * std::cos(ps[i].pose.theta);
  }
  const double mt = std::atan2(ms, mc);
  PoseCovariance cov{};
  for (size_t i = 0; i < ps.size(); ++i) {
    const double d[3] = {ps[i].pose.x - mx, ps[i].pose.y - my, normalize_angle(ps[i].pose.theta - mt)};
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) cov[3 * r + c] += w[i] * d[r] * d[c];
  }
  return cov;
}

void CorrectedOdometry::set_correction(int update, const PoseWithCovariance& map_pose, const Pose2& odometry) {
  update_ = update;
  at_update_ = map_pose;
  odometry_at_update_ = odometry;
}

PoseWithCovariance CorrectedOdometry::at(const Pose2& odometry) const {
  const Pose2 delta = between(odometry_at_update_, odometry);
  PoseWithCovariance out;
  out.pose = compose(at_update_.pose, delta);  // T ⊕ o with T = x_k ⊕ o_k⁻¹
  const double c = std::cos(at_update_.pose.theta), sn = std::sin(at_update_.pose.theta);
  // J_x Σ_k J_xᵀ: the heading's uncertainty at x_k swings the lever δ.
  const double j[9] = {1, 0, -sn * delta.x - c * delta.y, 0, 1, c * delta.x - sn * delta.y, 0, 0, 1};
  const PoseCovariance& k = at_update_.covariance;
  double jk[9] = {};
  for (int r = 0; r < 3; ++r)
    for (int col = 0; col < 3; ++col)
      for (int i = 0; i < 3; ++i) jk[3 * r + col] += j[3 * r + i] * k[static_cast<size_t>(3 * i + col)];
  for (int r = 0; r < 3; ++r)
    for (int col = 0; col < 3; ++col) {
      double v = 0;
      for (int i = 0; i < 3; ++i) v += jk[3 * r + i] * j[3 * col + i];
      out.covariance[static_cast<size_t>(3 * r + col)] = v;
    }
  // J_δ diag(σx², σy², σθ²) J_δᵀ, J_δ = diag(R(θ_k), 1).
  const MotionSigma s = model_.sigma(delta);
  const double vx = s.x * s.x, vy = s.y * s.y;
  out.covariance[0] += c * c * vx + sn * sn * vy;
  out.covariance[1] += c * sn * (vx - vy);
  out.covariance[3] += c * sn * (vx - vy);
  out.covariance[4] += sn * sn * vx + c * c * vy;
  out.covariance[8] += s.theta * s.theta;
  return out;
}

}  // namespace rbpf
