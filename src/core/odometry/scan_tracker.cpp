#include "core/odometry/scan_tracker.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

namespace rbpf {

ScanTracker::ScanTracker(const ScanTrackerOptions& options, const ParticleFilterOptions& filter)
    : options_(options),
      sensor_(filter),
      map_options_(filter),
      max_jump_m_(filter.max_odometry_jump_m),
      minimum_score_(filter.minimum_score),
      matcher_(filter),
      guard_(filter, filter, filter) {}

Pose2 ScanTracker::pass_on(const LaserScan& scan, const Pose2& step) {
  ++stats_.passed_on;
  last_output_ = compose(last_output_, step);
  last_step_ = step;
  last_raw_ = scan.odometry;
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
  if (map == nullptr || std::hypot(raw_step.x, raw_step.y) > max_jump_m_) return pass_on(scan, raw_step);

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
    const TranslationCurvature c = curvature(matcher_, *map, m.pose, points, map_options_.delta_m);
    const Pose2 correction{m.pose.x - predicted.x, m.pose.y - predicted.y, 0.0};
    const Pose2 kept = keep_constrained(correction, c, options_.tracker_degeneracy_ratio);
    if (kept.x != correction.x || kept.y != correction.y) ++stats_.degenerate;
    tracked = {predicted.x + kept.x, predicted.y + kept.y, m.pose.theta};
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
  return last_output_;
}

TranslationCurvature ScanTracker::curvature(const ScanMatcher& matcher, const GridMap& map, const Pose2& pose,
                                            const ScanPoints& scan, double step_m) {
  auto s = [&](int i, int j) {
    return matcher.score(map, {pose.x + i * step_m, pose.y + j * step_m, pose.theta}, scan);
  };
  const double s0 = s(0, 0), h2 = step_m * step_m;
  TranslationCurvature c;
  c.xx = -(s(1, 0) - 2.0 * s0 + s(-1, 0)) / h2;
  c.yy = -(s(0, 1) - 2.0 * s0 + s(0, -1)) / h2;
  c.xy = -(s(1, 1) - s(1, -1) - s(-1, 1) + s(-1, -1)) / (4.0 * h2);
  return c;
}

Pose2 ScanTracker::keep_constrained(const Pose2& correction, const TranslationCurvature& c, double ratio) {
  Eigen::Matrix2d a;
  a << c.xx, c.xy, c.xy, c.yy;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(a);  // eigenvalues ascending
  const double largest = eig.eigenvalues()(1);
  Eigen::Vector2d d(correction.x, correction.y);
  if (!(largest > 0.0)) return {0.0, 0.0, correction.theta};
  for (int k = 0; k < 2; ++k) {
    if (eig.eigenvalues()(k) >= ratio * largest) continue;
    const Eigen::Vector2d e = eig.eigenvectors().col(k);
    d -= d.dot(e) * e;
  }
  return {d.x(), d.y(), correction.theta};
}

}  // namespace rbpf
