#include "core/odometry/odometry_buffer.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rbpf {

OdometryBuffer::OdometryBuffer(const OdometryBufferParams& p) : params_(p) {
  const bool finite = std::isfinite(p.span_s) && std::isfinite(p.max_gap_s) &&
                      std::isfinite(p.max_extrapolation_s) && std::isfinite(p.clock_jump_s);
  if (!finite || !(p.max_gap_s > 0) || !(p.max_gap_s < p.clock_jump_s) || !(p.max_gap_s <= p.span_s) ||
      !(p.max_extrapolation_s >= 0))
    throw std::invalid_argument(
        "OdometryBuffer: need finite 0 < max_gap_s < clock_jump_s, max_gap_s <= span_s and "
        "max_extrapolation_s >= 0");
}

OdometryInsert OdometryBuffer::insert(double time_s, const Pose2& pose) {
  if (!std::isfinite(time_s)) {
    ++stats_.backwards;
    return OdometryInsert::kBackwards;
  }
  OdometryInsert result = OdometryInsert::kAccepted;
  if (!messages_.empty()) {
    const double step = time_s - newest_s();
    if (std::fabs(step) > params_.clock_jump_s) {
      if (step > 0) ++stats_.gaps;
      ++stats_.clock_jumps;
      messages_.clear();
      result = OdometryInsert::kClockJump;
    } else if (step <= 0) {
      ++stats_.backwards;
      return OdometryInsert::kBackwards;
    } else if (step > params_.max_gap_s) {
      ++stats_.gaps;
    }
  }
  messages_.push_back({time_s, pose});
  ++stats_.accepted;
  // Keep the newest message older than the span too: a query at exactly
  // newest - span_s still finds the message on its other side.
  while (messages_.size() > 2 && messages_[1].time_s < time_s - params_.span_s) messages_.pop_front();
  return result;
}

void OdometryBuffer::forget_before(double t) {
  while (messages_.size() > 2 && messages_[1].time_s <= t) messages_.pop_front();
}

void OdometryBuffer::keep_newest(size_t n) {
  while (messages_.size() > std::max<size_t>(n, 2)) messages_.pop_front();
}

OdometryAt OdometryBuffer::at(double t) const {
  OdometryAt out;
  if (messages_.empty()) return out;
  const TimedOdometry& newest = messages_.back();
  if (t > newest.time_s) {
    if (t - newest.time_s > params_.max_extrapolation_s) {
      out.lookup = OdometryLookup::kNotYet;
      return out;
    }
    out.lookup = OdometryLookup::kExtrapolated;
    out.pose = newest.pose;  // one message: hold it
    if (messages_.size() >= 2) {
      const TimedOdometry& prev = messages_[messages_.size() - 2];
      const double dt = newest.time_s - prev.time_s;
      if (dt <= params_.max_gap_s) out.pose = interpolate_pose(prev.pose, newest.pose, (t - prev.time_s) / dt);
    }
    return out;
  }
  if (!(t >= messages_.front().time_s)) {  // NaN lands here too
    out.lookup = OdometryLookup::kTooOld;
    return out;
  }
  // The first message at or after t; t is within [front, back].
  const auto after = std::lower_bound(messages_.begin(), messages_.end(), t,
                                      [](const TimedOdometry& m, double time) { return m.time_s < time; });
  if (after->time_s == t) {
    out.lookup = OdometryLookup::kInterpolated;
    out.pose = after->pose;
    return out;
  }
  const TimedOdometry& before = *(after - 1);
  const double dt = after->time_s - before.time_s;
  if (dt > params_.max_gap_s) {
    out.lookup = OdometryLookup::kInGap;
    return out;
  }
  out.lookup = OdometryLookup::kInterpolated;
  out.pose = interpolate_pose(before.pose, after->pose, (t - before.time_s) / dt);
  return out;
}

}  // namespace rbpf
