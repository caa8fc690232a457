#include "core/odometry/time_offset_fit.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rbpf {
namespace {

// Updates waiting for odometry: at 5 Hz updates and a 0.3 s window a handful;
// this only bounds a stream that stopped.
constexpr size_t kMaxWaiting = 64;

}  // namespace

TimeOffsetFit::TimeOffsetFit(const TimeOffsetFitParams& p) : params_(p) {
  if (!(p.step_s > 0) || !(p.step_s <= p.max_offset_s) || !(p.max_offset_s <= 10.0) ||
      !(p.max_offset_s / p.step_s <= 1e5) || !(p.sigma_xy_m > 0) || !(p.sigma_theta_rad > 0))
    throw std::invalid_argument(
        "TimeOffsetFit: need 0 < step_s <= max_offset_s <= 10 s, at most 1e5 steps, and sigmas > 0");
  const long half = std::lround(std::floor(p.max_offset_s / p.step_s + 1e-9));
  for (long i = -half; i <= half; ++i) candidates_s_.push_back(static_cast<double>(i) * p.step_s);
  cost_.assign(candidates_s_.size(), 0.0);
}

void TimeOffsetFit::add_update(double time_s, const Pose2& matched) {
  if (!std::isfinite(time_s)) return;
  const double last = !waiting_.empty() ? waiting_.back().time_s : have_previous_ ? previous_.time_s : -INFINITY;
  if (!(time_s > last)) restart();  // the clock went back: what waits belongs to the old one
  if (waiting_.size() == kMaxWaiting) {
    waiting_.pop_front();
    have_previous_ = false;
  }
  waiting_.push_back({time_s, matched});
}

bool TimeOffsetFit::odometry_at_candidates(const OdometryBuffer& odometry, double time_s,
                                           std::vector<Pose2>& out) const {
  out.resize(candidates_s_.size());
  for (size_t i = 0; i < candidates_s_.size(); ++i) {
    const OdometryAt q = odometry.at(time_s + candidates_s_[i]);
    if (q.lookup != OdometryLookup::kInterpolated) return false;
    out[i] = q.pose;
  }
  return true;
}

void TimeOffsetFit::restart() {
  waiting_.clear();
  have_previous_ = false;
}

void TimeOffsetFit::evaluate(const OdometryBuffer& odometry) {
  if (odometry.stats().clock_jumps != clock_jumps_seen_) {  // the odometry's stream started again
    clock_jumps_seen_ = odometry.stats().clock_jumps;
    restart();
  }
  while (!waiting_.empty() && !odometry.empty() && waiting_.front().time_s + params_.max_offset_s <= odometry.newest_s()) {
    const Update u = waiting_.front();
    waiting_.pop_front();
    if (!odometry_at_candidates(odometry, u.time_s, current_odometry_)) {
      have_previous_ = false;
      continue;
    }
    if (have_previous_) {
      const Pose2 matched = between(previous_.matched, u.matched);
      for (size_t i = 0; i < candidates_s_.size(); ++i) {
        const Pose2 odom = between(previous_odometry_[i], current_odometry_[i]);
        const double dx = (matched.x - odom.x) / params_.sigma_xy_m, dy = (matched.y - odom.y) / params_.sigma_xy_m;
        const double dth = normalize_angle(matched.theta - odom.theta) / params_.sigma_theta_rad;
        cost_[i] += dx * dx + dy * dy + dth * dth;
      }
      ++pairs_;
    }
    previous_ = u;
    previous_odometry_.swap(current_odometry_);
    have_previous_ = true;
  }
}

TimeOffsetEstimate TimeOffsetFit::estimate() const {
  TimeOffsetEstimate e;
  e.pairs = pairs_;
  if (pairs_ < params_.min_pairs) return e;
  const size_t best = static_cast<size_t>(std::min_element(cost_.begin(), cost_.end()) - cost_.begin());
  // At the edge of the grid the true offset may lie beyond it: no estimate.
  if (best == 0 || best + 1 == cost_.size()) return e;
  const double lo = cost_[best - 1], mid = cost_[best], hi = cost_[best + 1];
  const double curvature = lo - 2.0 * mid + hi;
  const double shift = curvature > 0 ? 0.5 * (lo - hi) / curvature : 0.0;  // in [-0.5, 0.5] steps
  e.valid = true;
  e.offset_s = candidates_s_[best] + shift * params_.step_s;
  // The curvature over a wider span than one step: the odometry's
  // interpolation makes e(d) piecewise quadratic, kinked between steps.
  const long want = std::max(1L, std::lround(kCurvatureSpan_s / params_.step_s));
  const long room = static_cast<long>(std::min(best, cost_.size() - 1 - best));
  const size_t k = static_cast<size_t>(std::min(want, room));
  const double span_s = static_cast<double>(k) * params_.step_s;
  const double a = (cost_[best - k] - 2.0 * mid + cost_[best + k]) / (2.0 * span_s * span_s);
  const double s2 = mid / std::max(1.0, 3.0 * static_cast<double>(pairs_) - 1.0);
  if (a > 0) e.uncertainty_s = std::sqrt(s2 / a);
  return e;
}

}  // namespace rbpf
