// OdometryBuffer: the last seconds of a wheel-odometry stream, and the
// odometry pose at any time inside them.
//
// A robot's laser and odometry arrive as separate streams at their own rates
// and phases; the filter wants u_t at each scan's time t. The pose at t is
// interpolated between the two messages around it in proportion to time
// (interpolate_pose, pose.h: x and y linearly, the heading along the shorter
// arc; over one odometry period, 10-20 ms, the robot's motion is close to a
// straight line at constant speed). Past the newest message it is
// extrapolated at the last segment's velocity, but only by
// max_extrapolation_s; further is "not yet", for the caller to wait for the
// next message.
//
// Messages must come in time order. One older than the newest (a driver
// re-sending, a reordered packet) is refused and counted; one more than
// clock_jump_s older, or newer by more than that, means the clock jumped
// (a restarted driver, a time sync): the buffer forgets the old stream and
// starts again from it, counted. A forward step of more than max_gap_s is a
// gap: counted, kept, and never interpolated across.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>

#include "core/common/pose.h"

namespace rbpf {

struct OdometryBufferParams {
  double span_s = 2.0;                // messages kept behind the newest
  double max_gap_s = 0.25;            // longest interval interpolated across
  double max_extrapolation_s = 0.05;  // past the newest message, at most
  double clock_jump_s = 1.0;          // a step in time this large (either way) restarts the stream
};

struct TimedOdometry {
  double time_s = 0.0;
  Pose2 pose;
};

enum class OdometryLookup {
  kInterpolated,  // between two messages (or exactly at one)
  kExtrapolated,  // past the newest by at most max_extrapolation_s
  kNotYet,        // further past the newest: wait for more, or give up
  kTooOld,        // before the oldest message kept
  kInGap,         // between two messages more than max_gap_s apart
  kEmpty,         // no message yet
};

struct OdometryAt {
  OdometryLookup lookup = OdometryLookup::kEmpty;
  Pose2 pose;  // set for kInterpolated and kExtrapolated
};

struct OdometryBufferStats {
  int64_t accepted = 0;
  int64_t backwards = 0;    // refused: not newer than the newest
  int64_t gaps = 0;         // forward steps over max_gap_s (clock jumps included)
  int64_t clock_jumps = 0;  // restarts of the stream
};

enum class OdometryInsert { kAccepted, kBackwards, kClockJump };

class OdometryBuffer {
 public:
  // Throws std::invalid_argument unless 0 < max_gap_s < clock_jump_s,
  // max_gap_s <= span_s and 0 <= max_extrapolation_s (all finite).
  explicit OdometryBuffer(const OdometryBufferParams& params = {});

  // The message is kept (kAccepted, or kClockJump after forgetting the
  // older ones) or refused (kBackwards). Non-finite input is the decoder's
  // to refuse; here it is refused as kBackwards.
  OdometryInsert insert(double time_s, const Pose2& pose);

  OdometryAt at(double time_s) const;
  // Drops the messages no query at or after time_s needs (the newest
  // message at or before it stays), for a caller that keeps a longer
  // history than span_s by need (a huge span_s) and trims it itself.
  void forget_before(double time_s);
  // Drops the oldest messages until at most max(n, 2) are left.
  void keep_newest(size_t n);

  bool empty() const { return messages_.empty(); }
  double newest_s() const { return messages_.back().time_s; }  // !empty()
  double oldest_s() const { return messages_.front().time_s; }  // !empty()
  size_t size() const { return messages_.size(); }
  const OdometryBufferStats& stats() const { return stats_; }
  const OdometryBufferParams& params() const { return params_; }

 private:
  OdometryBufferParams params_;
  std::deque<TimedOdometry> messages_;
  OdometryBufferStats stats_;
};

}  // namespace rbpf
