#include "core/odometry/log_time_offset.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rbpf {
namespace {

// The fit's copy of the stream: a log's scans come at 2-40 Hz with gaps of
// lost scans; a step up to max_gap_s is interpolated across, and only a step
// of clock_jump_s (either way) restarts the stream. span_s covers the fit's
// wait of max_offset_s behind the newest scan many times over.
OdometryBufferParams fit_stream_params() {
  OdometryBufferParams p;
  p.span_s = 30.0;
  p.max_gap_s = 1.0;
  p.max_extrapolation_s = 0.0;
  p.clock_jump_s = 5.0;
  return p;
}

// The stream behind the last popped scan kept for later lookups: the
// largest offset the fit may decide on, and a margin.
double kept_behind_s(const LogTimeOffsetParams& p) {
  return std::fabs(p.laser_time_offset_s) + p.fit_params.max_offset_s + 1.0;
}

}  // namespace

LogTimeOffsetParams log_time_offset_params(const LaserTimeOffsetOptions& options) {
  LogTimeOffsetParams p;
  p.laser_time_offset_s = options.laser_time_offset_s;
  p.fit = options.laser_time_offset_fit;
  return p;
}

LogTimeOffset::LogTimeOffset(const LogTimeOffsetParams& params)
    : params_(params), fit_odometry_(fit_stream_params()), fit_(params.fit_params) {
  if (!std::isfinite(params.laser_time_offset_s) || std::fabs(params.laser_time_offset_s) > 10.0)
    throw std::invalid_argument("LogTimeOffset: laser_time_offset_s must be finite and within 10 s");
  if (!(params.min_offset_s >= 0) || !(params.min_sigmas >= 0) || !(params.edge_sigmas >= 0))
    throw std::invalid_argument("LogTimeOffset: min_offset_s, min_sigmas and edge_sigmas must be >= 0");
  report_.applied_s = params.laser_time_offset_s;
}

void LogTimeOffset::push(LaserScan scan) {
  const double t = scan.timestamp_s;
  // A stamp at or before the newest (or not finite) adds nothing to the
  // stream; the scan itself goes on, for the filter to judge.
  if (std::isfinite(t) && (history_.empty() || t > history_.back().time_s)) {
    history_.push_back({t, scan.odometry});
    fit_odometry_.insert(t, scan.odometry);
    fit_.evaluate(fit_odometry_);
  }
  queue_.push_back(std::move(scan));
}

Pose2 LogTimeOffset::odometry_at(double time_s) const {
  const auto after = std::lower_bound(history_.begin(), history_.end(), time_s,
                                      [](const TimedOdometry& m, double t) { return m.time_s < t; });
  if (after == history_.end()) return history_.back().pose;
  if (after == history_.begin() || after->time_s == time_s) return after->pose;
  const TimedOdometry& a = *(after - 1);
  return interpolate_pose(a.pose, after->pose, (time_s - a.time_s) / (after->time_s - a.time_s));
}

bool LogTimeOffset::pop(LaserScan& scan) {
  if (queue_.empty()) return false;
  const double offset_s = report_.applied_s;
  if (offset_s != 0.0 && !history_.empty()) {
    const double want_s = queue_.front().timestamp_s + offset_s;
    if (!finished_ && std::isfinite(want_s) && !(history_.back().time_s >= want_s)) return false;
    if (std::isfinite(want_s)) queue_.front().odometry = odometry_at(want_s);
  }
  scan = std::move(queue_.front());
  queue_.pop_front();
  if (std::isfinite(scan.timestamp_s)) {
    const double keep_from_s = scan.timestamp_s - kept_behind_s(params_);
    while (history_.size() > 2 && history_[1].time_s <= keep_from_s) history_.pop_front();
  }
  return true;
}

void LogTimeOffset::report_update(double timestamp_s, const Pose2& matched) {
  fit_.add_update(timestamp_s, matched);
  fit_.evaluate(fit_odometry_);
  report_.estimate = fit_.estimate();
  if (!params_.fit || params_.laser_time_offset_s != 0.0 || report_.decided ||
      report_.estimate.pairs < params_.decide_after_pairs)
    return;
  report_.decided = true;
  report_.at_decision = report_.estimate;
  const TimeOffsetEstimate& e = report_.estimate;
  const double d = std::fabs(e.offset_s);
  const bool clear_of_zero = d >= params_.min_offset_s && d >= params_.min_sigmas * e.uncertainty_s;
  const bool inside_grid = params_.fit_params.max_offset_s - d >= params_.edge_sigmas * e.uncertainty_s;
  if (e.valid && clear_of_zero && inside_grid) {
    report_.applied = true;
    report_.applied_s = e.offset_s;
    report_.applied_from_s = timestamp_s;
  }
}

}  // namespace rbpf
