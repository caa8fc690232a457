// TimeOffsetFit: the laser-to-odometry time offset that best explains the
// filter's scan matches, so that a user can set laser_time_offset_s.
//
// If a scan's true time is its paired time t plus an unknown d, the odometry
// paired with it is that of a moment d too early, and the scan matcher
// corrects the difference. Between consecutive filter updates k-1 and k the
// matched motion between(m_{k-1}, m_k) then agrees best with the odometry
// motion between(o(t_{k-1} + d), o(t_k + d)) at the true d. For every
// candidate d on a grid over [-max_offset_s, max_offset_s] the fit sums
//   e(d) = sum_k |dxy_match - dxy_odom(d)|^2 / sigma_xy^2 + (dth_match - dth_odom(d))^2 / sigma_th^2
// and reports the d of least e, refined by a parabola through its neighbours.
// Its uncertainty is that of a least-squares fit whose residuals have the
// spread the least e(d) shows: with s^2 = e_min / (3 pairs - 1) and a the
// curvature of e at the minimum (e ~ e_min + a (d - d0)^2, measured over
// +- kCurvatureSpan_s or what the grid holds of it), sigma_d = sqrt(s^2 / a).
// Consecutive pairs share an update, so it is a nominal figure, for telling
// a clearly non-zero offset from none.
// Only changes of velocity tell offsets apart (at constant velocity every d
// gives the same motion): starts, stops and the beginnings and ends of turns.
//
// A candidate needs the odometry on both sides of t + d, so an update is
// evaluated once the buffer reaches t + max_offset_s; an update that the
// buffer cannot cover (a gap, a scan too old) breaks the chain of pairs, and
// so does a clock jump (an update stamped before the previous one, or a
// restart of the odometry buffer's stream): the sums so far are kept.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <vector>

#include "core/odometry/odometry_buffer.h"
#include "core/common/pose.h"

namespace rbpf {

struct TimeOffsetFitParams {
  double max_offset_s = 0.3;  // candidates in [-max, max]
  double step_s = 0.005;      // grid spacing
  size_t min_pairs = 10;      // pairs before an estimate is given
  double sigma_xy_m = 0.05;   // weights of the two terms of e(d)
  double sigma_theta_rad = 0.05;
};

struct TimeOffsetEstimate {
  bool valid = false;   // at least min_pairs pairs, and the least e(d) inside the grid
  double offset_s = 0;  // d: add it to laser_time_offset_s
  size_t pairs = 0;     // pairs of consecutive updates summed
  double uncertainty_s = INFINITY;  // sigma_d, set with valid (+inf where e(d) is flat)
};

class TimeOffsetFit {
 public:
  static constexpr double kCurvatureSpan_s = 0.02;

  // Throws std::invalid_argument unless 0 < step_s <= max_offset_s <= 10 s,
  // max_offset_s / step_s <= 1e5 and the sigmas are > 0.
  explicit TimeOffsetFit(const TimeOffsetFitParams& params = {});

  // A filter update: the time its scan was paired with odometry at, and the
  // pose the filter matched (the best particle's).
  void add_update(double time_s, const Pose2& matched);
  // Adds the pairs of every waiting update that `odometry` now covers.
  void evaluate(const OdometryBuffer& odometry);

  TimeOffsetEstimate estimate() const;
  size_t waiting() const { return waiting_.size(); }
  // The oldest update still to be evaluated (+inf if none): the odometry
  // from its time - max_offset_s on is still needed.
  double oldest_waiting_s() const { return waiting_.empty() ? INFINITY : waiting_.front().time_s; }

 private:
  struct Update {
    double time_s;
    Pose2 matched;
  };
  // Odometry at time_s + every candidate; false if one is not interpolated.
  void restart();  // forgets the waiting updates and the previous one
  bool odometry_at_candidates(const OdometryBuffer& odometry, double time_s, std::vector<Pose2>& out) const;

  TimeOffsetFitParams params_;
  std::vector<double> candidates_s_;
  std::vector<double> cost_;
  std::deque<Update> waiting_;
  bool have_previous_ = false;
  Update previous_{};
  std::vector<Pose2> previous_odometry_, current_odometry_;
  size_t pairs_ = 0;
  int64_t clock_jumps_seen_ = 0;
};

}  // namespace rbpf
