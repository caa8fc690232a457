// LogTimeOffset: the laser-to-odometry time offset of a log whose scans carry
// their odometry (a CARMEN log: one odometry pose per scan), estimated as the
// log is mapped and applied once it is clearly non-zero.
//
// The scans' own (timestamp, odometry) pairs are an odometry stream. A scan
// at t is given the pose of that stream interpolated at t + offset (the
// convention of ScanPairing: a scan's time on the odometry's clock is its
// stamp + laser_time_offset_s); with offset 0 the scan passes unchanged,
// bit for bit. Interpolation is linear between the neighbouring scans' poses
// (interpolate_pose) and across gaps too (a log's gap is lost scans, the line
// between is the best guess); before the first pose and after the last the
// nearest pose is taken.
//
// The estimate is TimeOffsetFit's on this stream: the filter's matched poses
// at its updates (report_update) against the stream's motion at each
// candidate offset. The fit compares with the stream itself, not with the
// retimed scans, so its d is the offset in absolute terms whatever is
// applied. With fit on and laser_time_offset_s = 0, once the fit has
// decide_after_pairs pairs it decides, once: the offset is applied from the
// next scan on when the estimate is valid, |d| >= min_offset_s and |d| >=
// min_sigmas * its uncertainty, and it lies edge_sigmas * its uncertainty
// inside the fit's grid (a least e(d) near max_offset_s may be a slope
// falling beyond it, not a minimum); else nothing ever changes. A non-zero
// laser_time_offset_s is the user's: applied from the first scan, the fit
// only reported.
//
// Deterministic: what it does depends on the scans and the matches only.
#pragma once

#include <cstddef>
#include <deque>

#include "core/common/laser_scan.h"
#include "core/odometry/odometry_buffer.h"
#include "core/odometry/time_offset_fit.h"

namespace rbpf {

// The parameters a user sets (bases of SlamConfig; config_table.cpp names them).
struct LaserTimeOffsetOptions {
  double laser_time_offset_s = 0.0;   // a scan's odometry is the log's at its stamp + this; 0 and fit: estimated
  bool laser_time_offset_fit = true;  // estimate the offset and apply it when clearly non-zero
};

struct LogTimeOffsetParams {
  double laser_time_offset_s = 0.0;
  bool fit = true;
  TimeOffsetFitParams fit_params;
  size_t decide_after_pairs = 100;  // pairs of consecutive updates before the decision
  // An offset smaller than this is never applied: at 0.5 m/s it moves a
  // scan's odometry by under 2.5 cm, half a default cell, which the matcher
  // corrects anyway; the fit's nominal uncertainty alone is too optimistic
  // (its pairs share updates) to let smaller ones change a run.
  double min_offset_s = 0.05;
  double min_sigmas = 5.0;          // nor one within this many of its uncertainty of zero
  double edge_sigmas = 2.0;         // nor one within this many of the fit's grid's edge
};

LogTimeOffsetParams log_time_offset_params(const LaserTimeOffsetOptions& options);

struct LogTimeOffsetReport {
  TimeOffsetEstimate estimate;      // the fit over every update so far
  bool decided = false;             // the fit reached decide_after_pairs (fit on, no offset given)
  TimeOffsetEstimate at_decision;   // the estimate it decided on
  bool applied = false;             // applied_s is not the given offset
  double applied_s = 0.0;           // the offset applied to the scans now
  double applied_from_s = 0.0;      // the stamp of the update after which it was (applied only)
};

class LogTimeOffset {
 public:
  // Throws std::invalid_argument unless laser_time_offset_s is finite and
  // within 10 s, min_offset_s, min_sigmas and edge_sigmas are >= 0 and the fit's
  // parameters are valid (TimeOffsetFit).
  explicit LogTimeOffset(const LogTimeOffsetParams& params);

  // The next scan of the log, in the log's order.
  void push(LaserScan scan);
  // The end of the log: every scan left can be popped.
  void finish() { finished_ = true; }
  // Moves the oldest scan into `scan`, its odometry that of its stamp +
  // the applied offset; false while none is ready (the stream does not yet
  // reach a positive offset past it) or none is left.
  bool pop(LaserScan& scan);
  // A filter update of a popped scan: its timestamp_s and the pose the filter
  // matched (the best particle's). May decide the offset.
  void report_update(double timestamp_s, const Pose2& matched);

  const LogTimeOffsetReport& report() const { return report_; }

 private:
  Pose2 odometry_at(double time_s) const;

  LogTimeOffsetParams params_;
  std::deque<LaserScan> queue_;
  std::deque<TimedOdometry> history_;  // the stream, in time order, trimmed behind the scans popped
  OdometryBuffer fit_odometry_;        // the same stream, for the fit
  TimeOffsetFit fit_;
  LogTimeOffsetReport report_;
  bool finished_ = false;
};

}  // namespace rbpf
