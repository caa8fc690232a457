#include "core/odometry/scan_tracker.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

namespace rbpf {
namespace {

// Floors of the odometry's deviations: standing still, the odometry is
// trusted to a millimetre and a milliradian, not infinitely.
constexpr double kFloor_m = 0.001;
constexpr double kFloor_rad = 0.001;

}  // namespace

ScanTracker::ScanTracker(const ScanTrackerOptions& options, const ParticleFilterOptions& filter)
    : options_(options),
      sensor_(filter),
      map_options_(filter),
      max_jump_m_(filter.max_odometry_jump_m),
      minimum_score_(filter.minimum_score),
      matcher_(filter),
      guard_(filter, filter, filter),
      motion_(filter),
      corrects_odometry_(options.tracker_corrects_odometry),
      likelihood_gain_(1.0 / (filter.ogain * (filter.ogain_particles > 0 ? filter.ogain_particles : filter.particles))) {}

Pose2 ScanTracker::pass_on(const LaserScan& scan, const Pose2& step) {
  ++stats_.passed_on;
  return hand_on(scan, step);
}

Pose2 ScanTracker::hand_on(const LaserScan& scan, const Pose2& step) {
  last_step_ = step;
  last_raw_ = scan.odometry;
  // The raw odometry's frame still: its own pose, bit for bit.
  last_output_ = corrected_ ? compose(last_output_, step) : scan.odometry;
  return last_output_;
}

Pose2 ScanTracker::track(const LaserScan& scan, const GridMap* map, const Pose2& previous_pose) {
  if (scan_input_problem(scan) != nullptr) return scan.odometry;
  const double dt_s = started_ ? scan.timestamp_s - last_time_s_ : 0.0;
  if (!started_) {
    started_ = true;
    first_odometry_ = last_raw_ = last_output_ = scan.odometry;
    last_time_s_ = scan.timestamp_s;
    ++stats_.passed_on;
    return last_output_;
  }
  const Pose2 raw_step = between(last_raw_, scan.odometry);
  const bool laser_only = scan.odometry.x == first_odometry_.x && scan.odometry.y == first_odometry_.y &&
                          scan.odometry.theta == first_odometry_.theta;
  stats_.laser_only = laser_only;
  // Constant velocity: the previous corrected increment over this interval
  // (none when time stood still or went back).
  Pose2 step = raw_step;
  if (laser_only) {
    const double f = last_dt_s_ > 0.0 && dt_s > 0.0 ? std::min(dt_s / last_dt_s_, 2.0) : 0.0;
    step = {f * last_step_.x, f * last_step_.y, f * last_step_.theta};
  }
  last_time_s_ = scan.timestamp_s;
  last_dt_s_ = dt_s;
  if (!laser_only && !corrects_odometry_) {  // wheel odometry, left as it is
    ++stats_.wheel_odometry;
    return hand_on(scan, raw_step);
  }
  if (map == nullptr || std::hypot(raw_step.x, raw_step.y) > max_jump_m_) return pass_on(scan, raw_step);

  const Stopwatch watch;
  const ScanPoints points = make_scan_points(scan, sensor_, map_options_);
  const Pose2 predicted = compose(previous_pose, step);
  MatchResult m = matcher_.match(*map, predicted, points);
  ++stats_.scans;
  const double fraction = TrackingGuard::score_fraction(m.score, points);
  if (guard_.due(fraction, 0.0)) {
    ++stats_.searches;
    const MatchResult searched = guard_.search(matcher_, *map, predicted, points);
    if (guard_.beats(m.score, searched.score)) {
      ++stats_.searches_taken;
      m = searched;
    }
  }
  Pose2 tracked = predicted;
  if (m.score > minimum_score_) {
    guard_.observe(TrackingGuard::score_fraction(m.score, points));
    // The angular step moves the farthest matched point by one cell.
    double reach_m = 1.0;
    for (const BeamPoint& q : points.matched)
      reach_m = std::max(reach_m, std::hypot(q.x + points.laser_offset.x, q.y + points.laser_offset.y));
    const Eigen::Matrix3d information =
        likelihood_gain_ * match_information(matcher_, *map, m.pose, points, map_options_.delta_m, map_options_.delta_m / reach_m);
    Eigen::Matrix3d prior = uninformative();
    if (!laser_only) {
      // The motion model's deviations of u_t, in the frame of x_{t-1}, floored
      // so that standing still still leaves Σ invertible.
      const MotionSigma sd = motion_.sigma(raw_step);
      const double sx = std::max(sd.x, kFloor_m), sy = std::max(sd.y, kFloor_m), st = std::max(sd.theta, kFloor_rad);
      const double c = std::cos(previous_pose.theta), s = std::sin(previous_pose.theta);
      Eigen::Matrix2d rot;
      rot << c, -s, s, c;
      prior.setZero();
      prior.topLeftCorner<2, 2>() = rot * Eigen::Vector2d(sx * sx, sy * sy).asDiagonal() * rot.transpose();
      prior(2, 2) = st * st;
    }
    bool gated = false;
    tracked = fuse(predicted, prior, m.pose, information, &gated);
    stats_.odometry_faults += gated && !laser_only;
  } else {
    ++stats_.unmatched;
  }

  const Pose2 corrected_step = between(previous_pose, tracked);
  const Pose2 off = between(compose(previous_pose, raw_step), tracked);
  const double off_m = std::hypot(off.x, off.y), off_rad = std::fabs(off.theta);
  if (!laser_only) {
    stats_.max_correction_m = std::max(stats_.max_correction_m, off_m);
    stats_.max_correction_rad = std::max(stats_.max_correction_rad, off_rad);
    if (off_m > options_.tracker_disagreement_m || off_rad > options_.tracker_disagreement_rad)
      ++stats_.disagreements;
  }
  last_output_ = compose(last_output_, corrected_step);
  last_step_ = corrected_step;
  last_raw_ = scan.odometry;
  corrected_ = true;
  stats_.time_s += watch.seconds();
  return last_output_;
}

Eigen::Matrix3d ScanTracker::uninformative() { return Eigen::Vector3d(1.0, 1.0, 1.0).asDiagonal(); }

Eigen::Matrix3d ScanTracker::match_information(const ScanMatcher& matcher, const GridMap& map, const Pose2& pose,
                                               const ScanPoints& scan, double step_m, double step_rad) {
  auto l = [&](double dx, double dy, double dt) {
    return matcher.score_and_likelihood(map, {pose.x + dx, pose.y + dy, pose.theta + dt}, scan).log_likelihood;
  };
  const double l0 = l(0.0, 0.0, 0.0), h = step_m, h2 = step_m * step_m;
  // Translation: the 2x2 Hessian, its negative curvatures clipped.
  Eigen::Matrix2d hessian;
  hessian(0, 0) = (l(h, 0.0, 0.0) - 2.0 * l0 + l(-h, 0.0, 0.0)) / h2;
  hessian(1, 1) = (l(0.0, h, 0.0) - 2.0 * l0 + l(0.0, -h, 0.0)) / h2;
  hessian(0, 1) = hessian(1, 0) = (l(h, h, 0.0) - l(h, -h, 0.0) - l(-h, h, 0.0) + l(-h, -h, 0.0)) / (4.0 * h2);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(-hessian);
  const Eigen::Vector2d curvature = eig.eigenvalues().cwiseMax(0.0);
  Eigen::Matrix3d information = Eigen::Matrix3d::Zero();
  information.topLeftCorner<2, 2>() = eig.eigenvectors() * curvature.asDiagonal() * eig.eigenvectors().transpose();
  // Rotation on its own: its cross terms with translation would take a step
  // that moves the far points by several cells, off the likelihood's kernel.
  information(2, 2) = std::max(0.0, -(l(0.0, 0.0, step_rad) - 2.0 * l0 + l(0.0, 0.0, -step_rad)) / (step_rad * step_rad));
  return information;
}

Pose2 ScanTracker::fuse(const Pose2& predicted, const Eigen::Matrix3d& prior_covariance, const Pose2& matched,
                        const Eigen::Matrix3d& information, bool* gated) {
  const Eigen::Vector3d d(matched.x - predicted.x, matched.y - predicted.y,
                          normalize_angle(matched.theta - predicted.theta));
  // The disagreement's squared Mahalanobis distance under Σ + I⁻¹ (a
  // direction without information adds an uncertainty of 1e6, i.e. none).
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(information);
  const Eigen::Vector3d inverse_curvature = eig.eigenvalues().cwiseMax(1e-6).cwiseInverse();
  const Eigen::Matrix3d match_covariance = eig.eigenvectors() * inverse_curvature.asDiagonal() * eig.eigenvectors().transpose();
  const bool fault = d.dot((prior_covariance + match_covariance).ldlt().solve(d)) > kGate;
  if (gated != nullptr) *gated = fault;
  const Eigen::Matrix3d prior_information = (fault ? uninformative() : prior_covariance).inverse();
  const Eigen::Vector3d step = (prior_information + information).ldlt().solve(information * d);
  return {predicted.x + step.x(), predicted.y + step.y(), normalize_angle(predicted.theta + step.z())};
}

}  // namespace rbpf
