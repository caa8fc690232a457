// ScanTracker: the laser's correction of the odometry at every scan, between
// the filter's updates (docs/design/tracker.md).
//
// Between two updates the filter moves its particles by the odometry alone,
// for up to linear_update_m or angular_update_rad. Odometry that runs ahead of
// the laser, under-reports a fast turn or slips then carries every motion
// sample out of the climb's basin by the next update, and the filter loses
// track inside one loop, where no loop closure can repair it. The tracker
// matches every scan on the best particle's map near the robot (the part
// Cartographer's real-time correlative matcher plays in front of its local
// optimisation, Hess et al. 2016) and gives the filter the laser-corrected
// increment in place of the wheels':
//   predict:    x̂_t = x_{t-1} ⊕ u_t, x_{t-1} the best particle's pose after
//               the previous scan and u_t the odometry's increment since it;
//   match:      the filter's climb (ScanMatcher::match) from x̂_t; when its
//               score per matched beam falls far below the typical one
//               (TrackingGuard::due), the guard's wide correlative search, taken
//               only when it beats the climb (TrackingGuard::beats); no match
//               (score <= minimum_score) keeps x̂_t;
//   fuse:       the two estimates of x_t weighed by what each knows: the
//               prediction's covariance Σ is the motion model's for u_t
//               (motion_model.h, the noise the filter samples), the match's
//               information I the curvature at the match (central
//               differences) of the observation log-likelihood as the
//               filter's weights believe it (times the weight gain
//               1 / (ogain ogain_particles): the beams are far from
//               independent, and the gain is the filter's own measure of how
//               far), so
//                   x_t = x̂_t + (Σ⁻¹ + I)⁻¹ I (x_m - x̂_t).
//               Along a direction the laser cannot tell (a corridor along its
//               length: I has no curvature there) the odometry is kept; where
//               the odometry's increment is small and good, the match's jitter
//               barely moves it; where the two disagree beyond what Σ and I⁻¹
//               allow (a squared Mahalanobis distance above the χ² 95% point
//               of 3 degrees of freedom), the odometry is the fault (slip, a
//               lost turn, latency) and Σ is taken as uninformative, so the
//               laser decides wherever it can;
// Laser-only: while the odometry has not moved since the first scan (a log
// without odometry, `simulate --odom none`), u_t is the previous corrected
// increment scaled to this scan's interval (constant velocity), with the
// uninformative Σ: the degenerate directions keep that prediction.
// A step longer than max_odometry_jump_m is passed on unmatched: the filter
// takes it as a discontinuity. Deterministic and serial: one climb and 12
// likelihood evaluations per scan, a guard search only where the climb is lost.
#pragma once

#include <cstddef>

#include <Eigen/Core>

#include "core/common/laser_scan.h"
#include "core/common/stopwatch.h"
#include "core/common/pose.h"
#include "core/filter/motion_model.h"
#include "core/filter/particle_filter_options.h"
#include "core/map/grid_map.h"
#include "core/map/scan_points.h"
#include "core/matching/scan_matcher.h"
#include "core/matching/tracking_guard.h"

namespace rbpf {

// The tracker's parameters, the only copy of their defaults.
struct ScanTrackerOptions {
  bool scan_tracker = false;  // off by default: laser-only runs ask for it (see tracker_corrects_odometry)
  // Also correct wheel odometry that moves. Off by default: the tracker then
  // acts only where a log has no odometry (laser-only) and passes moving
  // odometry through untouched. The correction feeds back on itself (the map
  // it matches on is made from the poses it corrected), and on a benchmark log
  // at a high particle count it drove the map off where the plain filter did
  // not (docs/design/tracker.md, "Wheel odometry").
  bool tracker_corrects_odometry = false;
  // A scan whose correction (û_t against u_t) exceeds either counts as a
  // disagreement with the odometry (reported, never acted on): a correction
  // of a map cell or two is the match's own jitter.
  double tracker_disagreement_m = 0.1;
  double tracker_disagreement_rad = 0.05;
};

struct TrackerStats {
  size_t scans = 0;          // scans tracked (matched against a map)
  size_t unmatched = 0;      // ... whose climb matched nothing: the prediction kept
  size_t searches = 0;       // ... where the guard searched
  size_t searches_taken = 0; // ... and its pose was taken
  size_t odometry_faults = 0;  // ... where the odometry disagreed beyond its noise (Σ uninformative)
  size_t disagreements = 0;  // ... whose correction exceeded tracker_disagreement_m or _rad
  size_t passed_on = 0;      // scans passed on untracked (first scan, no map, jump, bad input)
  size_t wheel_odometry = 0; // moving odometry passed through (tracker_corrects_odometry off)
  bool laser_only = false;   // the odometry never moved: constant-velocity prediction
  double max_correction_m = 0.0;
  double max_correction_rad = 0.0;
  double time_s = 0.0;       // wall-clock seconds in track()
};

class ScanTracker {
 public:
  ScanTracker(const ScanTrackerOptions& options, const ParticleFilterOptions& filter);

  // The corrected odometry c_t for `scan`. `map` is the best particle's map
  // and `previous_pose` its pose after the previous scan (ignored on the first
  // scan; nullptr: nothing to match on, the step is passed on). A scan that
  // scan_input_problem() rejects gets its own odometry back and leaves the
  // tracker as it was (the filter drops it).
  Pose2 track(const LaserScan& scan, const GridMap* map, const Pose2& previous_pose);

  const TrackerStats& stats() const { return stats_; }

  // I: minus the Hessian of log p(z | m, x) at `pose`, by central
  // differences: in translation the 2x2 block `step_m` apart, in rotation
  // the diagonal alone `step_rad` apart (no cross terms); negative
  // curvatures (no information) clipped to 0.
  static Eigen::Matrix3d match_information(const ScanMatcher& matcher, const GridMap& map, const Pose2& pose,
                                           const ScanPoints& scan, double step_m, double step_rad);
  // x̂ + (Σ⁻¹ + I)⁻¹ I (x_m - x̂), Σ positive definite; `gated` (optional)
  // says whether the disagreement exceeded the χ² gate, in which case Σ was
  // replaced by the uninformative one.
  static Pose2 fuse(const Pose2& predicted, const Eigen::Matrix3d& prior_covariance, const Pose2& matched,
                    const Eigen::Matrix3d& information, bool* gated = nullptr);
  // The uninformative prior: 1 m and 1 rad standard deviations.
  static Eigen::Matrix3d uninformative();
  // The χ² 95% point of 3 degrees of freedom.
  static constexpr double kGate = 7.815;

 private:
  Pose2 pass_on(const LaserScan& scan, const Pose2& step);
  // The odometry's step handed on uncorrected (the scan's own pose while nothing was corrected).
  Pose2 hand_on(const LaserScan& scan, const Pose2& step);

  ScanTrackerOptions options_;
  SensorOptions sensor_;
  MapOptions map_options_;
  double max_jump_m_, minimum_score_;
  ScanMatcher matcher_;
  TrackingGuard guard_;
  MotionModel motion_;
  bool corrects_odometry_;
  bool corrected_ = false;  // an output differed from the raw odometry: its frame is the tracker's
  double likelihood_gain_;  // the filter's weight gain (ParticleFilter::weight_gain at N = particles)
  TrackerStats stats_;

  bool started_ = false;
  Pose2 first_odometry_;  // raw, of the first scan: laser-only until the odometry leaves it
  Pose2 last_raw_;        // raw odometry of the previous scan
  Pose2 last_output_;     // c_{t-1}
  Pose2 last_step_;       // û_{t-1}
  double last_time_s_ = 0.0, last_dt_s_ = 0.0;
};

}  // namespace rbpf
