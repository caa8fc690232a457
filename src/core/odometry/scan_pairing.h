// ScanPairing: which odometry each laser scan gets, and when it is handed to
// the filter. The policy of a live source (lcm/live_input.h) without its
// transport: no clock, no thread, no lock; the caller passes the wall time.
//
// A scan stamped s on the laser's clock is at t = s + laser_time_offset_s on
// the odometry's clock and gets the odometry interpolated at t
// (odometry_buffer.h). A scan newer than the newest odometry waits for the
// next message, at most odometry_wait_s of wall time (and while fewer than
// kMaxWaitingScans wait); when its wait runs out it is extrapolated if it lies
// within max_extrapolation_s of the newest, else dropped. Scans older than
// the buffer, inside an odometry gap or stamped at or before the previous scan
// are dropped too; a laser stamp more than clock_jump_s before the previous
// one is a reset of the laser's clock: counted, and the scan is kept. Each
// reason has its counter. (pairing = kLatest is the older rule, each scan with
// the latest odometry message, kept for comparison.)
//
// Scans wait for odometry in time order: one that cannot be paired yet holds
// back those after it. A paired scan that the filter would refuse
// (scan_input_problem) is rejected, with the reason; the others are ready for
// the filter. When max_pending are already ready, the oldest is dropped and
// counted, GMapping's "skipped steps".
//
// report_update() hands back the filter's matches, from which a TimeOffsetFit
// estimates the offset that would explain them best (stats().time_offset). The
// fit keeps its own copy of the odometry, for as long as an update may still
// be reported for it, so that it does not depend on how far behind the filter
// runs.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>

#include "core/common/laser_scan.h"
#include "core/odometry/odometry_buffer.h"
#include "core/odometry/time_offset_fit.h"

namespace rbpf {

enum class OdometryPairing { kInterpolate, kLatest };

struct ScanPairingParams {
  OdometryPairing pairing = OdometryPairing::kInterpolate;
  double laser_time_offset_s = 0.0;  // a scan's time on the odometry's clock is its stamp + this
  double odometry_wait_s = 0.2;      // wall time a scan may wait for odometry after it
  size_t max_pending = 1;            // paired scans waiting for the filter
  OdometryBufferParams odometry;
  TimeOffsetFitParams time_offset_fit;
};

struct ScanPairingStats {
  int64_t without_odometry = 0;     // laser before any odometry: not usable
  int64_t older_than_odometry = 0;  // dropped: before the oldest buffered odometry
  int64_t in_odometry_gap = 0;      // dropped: between odometry messages over max_gap_s apart
  int64_t odometry_timeout = 0;     // dropped: no odometry after it within odometry_wait_s
  int64_t laser_backwards = 0;      // dropped: stamped at or before the previous scan
  int64_t laser_clock_jumps = 0;    // laser stamps that went back more than clock_jump_s (kept)
  int64_t extrapolated = 0;         // paired past the newest odometry (within the bound)
  int64_t rejected = 0;             // refused by scan_input_problem, before or after pairing
  int64_t dropped = 0;              // ready scans dropped because max_pending were ready
  OdometryBufferStats odometry;     // backwards, gaps and clock jumps of the odometry stream
  TimeOffsetEstimate time_offset;   // d: laser_time_offset_s + d fits the matches best
};

class ScanPairing {
 public:
  // Scans waiting for odometry at most: at 40 Hz and the default 0.2 s wait,
  // 8 wait. This bounds a laser whose odometry stopped.
  static constexpr size_t kMaxWaitingScans = 64;
  // The fit's odometry history at most (at 100 Hz, 2.8 hours): bounds it when
  // the filter falls that far behind a replay.
  static constexpr size_t kMaxFitOdometry = 1000000;

  // Throws std::invalid_argument unless laser_time_offset_s is finite and
  // within 10 s, odometry_wait_s is in [0, 10] s, max_pending >= 1 and the
  // odometry buffer's and the fit's parameters are valid.
  explicit ScanPairing(const ScanPairingParams& params);

  // An odometry message at time_s on the odometry's clock, received at
  // now_wall_s; pairs the waiting scans it allows. kBackwards: refused, and
  // nothing else changes.
  OdometryInsert add_odometry(double time_s, const Pose2& pose, double now_wall_s);
  // A laser scan stamped laser_stamp_s on the laser's clock, received at
  // now_wall_s. Its timestamp_s and odometry are set here; the other fields
  // are the caller's.
  void add_scan(LaserScan scan, double laser_stamp_s, double now_wall_s);
  // Pairs or drops the waiting scans whose wait has run out at now_wall_s.
  void expire(double now_wall_s);

  bool has_waiting() const { return !waiting_.empty(); }
  bool has_ready() const { return !ready_.empty(); }
  // Moves the oldest ready scan into `scan`; false if none is ready.
  bool take(LaserScan& scan);
  // A filter update of a scan from take(): its timestamp_s and the pose the
  // filter matched, for the time offset fit.
  void report_update(double timestamp_s, const Pose2& matched);

  ScanPairingStats stats() const;
  int64_t rejected() const { return stats_.rejected; }  // stats().rejected, without the fit's estimate
  // What scan_input_problem said of the latest rejected scan (nullptr if none).
  const char* last_problem() const { return last_problem_; }

 private:
  struct WaitingScan {
    LaserScan scan;  // odometry not set yet
    double deadline_wall_s;
  };
  // Pairs the waiting scans that can be paired now, in order; with
  // now_wall_s past a scan's deadline it is extrapolated or dropped.
  void pair_waiting(double now_wall_s);
  void make_ready(LaserScan&& scan);
  void reject(const char* problem);
  void trim_fit_odometry();

  ScanPairingParams params_;
  std::deque<WaitingScan> waiting_;  // in time order
  std::deque<LaserScan> ready_;
  ScanPairingStats stats_;
  const char* last_problem_ = nullptr;
  OdometryBuffer odometry_;
  OdometryBuffer fit_odometry_;  // the same messages, trimmed by trim_fit_odometry
  TimeOffsetFit fit_;
  bool handed_out_ = false;
  double handed_out_s_ = 0.0;  // the time of the scan take() returned last
  bool have_laser_time_ = false;
  double last_laser_time_s_ = 0.0;
};

}  // namespace rbpf
