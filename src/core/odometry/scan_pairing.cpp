#include "core/odometry/scan_pairing.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

namespace rbpf {

namespace {

OdometryBufferParams fit_odometry_params(OdometryBufferParams p) {
  p.span_s = 1e9;  // trimmed by need instead
  return p;
}

const ScanPairingParams& checked(const ScanPairingParams& p) {
  if (!std::isfinite(p.laser_time_offset_s) || std::fabs(p.laser_time_offset_s) > 10.0)
    throw std::invalid_argument("ScanPairing: laser_time_offset_s must be finite and within 10 s");
  if (!std::isfinite(p.odometry_wait_s) || p.odometry_wait_s < 0 || p.odometry_wait_s > 10.0)
    throw std::invalid_argument("ScanPairing: odometry_wait_s must be in [0, 10] s");
  if (p.max_pending == 0) throw std::invalid_argument("ScanPairing: max_pending must be >= 1");
  return p;
}

}  // namespace

ScanPairing::ScanPairing(const ScanPairingParams& params)
    : params_(checked(params)),
      odometry_(params.odometry),
      fit_odometry_(fit_odometry_params(params.odometry)),
      fit_(params.time_offset_fit) {}

OdometryInsert ScanPairing::add_odometry(double time_s, const Pose2& pose, double now_wall_s) {
  const OdometryInsert inserted = odometry_.insert(time_s, pose);
  if (inserted == OdometryInsert::kBackwards) return inserted;
  fit_odometry_.insert(time_s, pose);  // the same messages: the same verdict
  pair_waiting(now_wall_s);
  fit_.evaluate(fit_odometry_);
  trim_fit_odometry();
  return inserted;
}

void ScanPairing::trim_fit_odometry() {
  // Still needed: the odometry around every scan that may yet be reported
  // (the one handed out last, those ready or waiting, and the updates the
  // fit waits on), and around any scan to come (one span back from the newest).
  double needed = fit_odometry_.newest_s() - params_.odometry.span_s;
  needed = std::min(needed, fit_.oldest_waiting_s());
  if (handed_out_) needed = std::min(needed, handed_out_s_);
  if (!ready_.empty()) needed = std::min(needed, ready_.front().timestamp_s);
  if (!waiting_.empty()) needed = std::min(needed, waiting_.front().scan.timestamp_s);
  fit_odometry_.forget_before(needed - params_.time_offset_fit.max_offset_s);
  fit_odometry_.keep_newest(kMaxFitOdometry);
}

void ScanPairing::reject(const char* problem) {
  ++stats_.rejected;
  last_problem_ = problem;
}

void ScanPairing::make_ready(LaserScan&& scan) {
  // With its odometry: what the filter would drop silently is rejected here, with the reason.
  if (const char* problem = scan_input_problem(scan)) return reject(problem);
  if (ready_.size() >= params_.max_pending) {
    ready_.pop_front();
    ++stats_.dropped;
  }
  ready_.push_back(std::move(scan));
}

void ScanPairing::pair_waiting(double now_wall_s) {
  while (!waiting_.empty()) {
    WaitingScan& w = waiting_.front();
    const OdometryAt q = odometry_.at(w.scan.timestamp_s);
    const bool waited_out = now_wall_s >= w.deadline_wall_s || waiting_.size() > kMaxWaitingScans;
    bool paired = false;
    switch (q.lookup) {
      case OdometryLookup::kInterpolated:
        paired = true;
        break;
      case OdometryLookup::kExtrapolated:  // the next message may still come: wait for it
      case OdometryLookup::kNotYet:
      case OdometryLookup::kEmpty:
        if (!waited_out) return;
        if (q.lookup == OdometryLookup::kExtrapolated) {
          paired = true;
          ++stats_.extrapolated;
        } else if (q.lookup == OdometryLookup::kEmpty) {
          ++stats_.without_odometry;
        } else {
          ++stats_.odometry_timeout;
        }
        break;
      case OdometryLookup::kTooOld:
        ++stats_.older_than_odometry;
        break;
      case OdometryLookup::kInGap:
        ++stats_.in_odometry_gap;
        break;
    }
    if (paired) {
      w.scan.odometry = q.pose;
      make_ready(std::move(w.scan));
    }
    waiting_.pop_front();
  }
}

void ScanPairing::expire(double now_wall_s) { pair_waiting(now_wall_s); }

void ScanPairing::add_scan(LaserScan scan, double laser_stamp_s, double now_wall_s) {
  scan.timestamp_s = laser_stamp_s + params_.laser_time_offset_s;
  scan.odometry = Pose2{};
  // The same checks as make_ready(), before the scan waits (its odometry is 0 until paired).
  if (const char* problem = scan_input_problem(scan)) return reject(problem);
  if (have_laser_time_) {
    const double step = scan.timestamp_s - last_laser_time_s_;
    if (step < -params_.odometry.clock_jump_s) {
      ++stats_.laser_clock_jumps;  // the laser's clock was reset: start again from here
    } else if (step <= 0) {
      ++stats_.laser_backwards;
      return;
    }
  }
  have_laser_time_ = true;
  last_laser_time_s_ = scan.timestamp_s;
  if (params_.pairing == OdometryPairing::kLatest) {
    if (odometry_.empty()) {
      ++stats_.without_odometry;
      return;
    }
    scan.odometry = odometry_.at(odometry_.newest_s()).pose;
    return make_ready(std::move(scan));
  }
  waiting_.push_back({std::move(scan), now_wall_s + params_.odometry_wait_s});
  pair_waiting(now_wall_s);
}

bool ScanPairing::take(LaserScan& scan) {
  if (ready_.empty()) return false;
  scan = std::move(ready_.front());
  ready_.pop_front();
  handed_out_ = true;
  handed_out_s_ = scan.timestamp_s;
  return true;
}

void ScanPairing::report_update(double timestamp_s, const Pose2& matched) {
  fit_.add_update(timestamp_s, matched);
  fit_.evaluate(fit_odometry_);
}

ScanPairingStats ScanPairing::stats() const {
  ScanPairingStats s = stats_;
  s.odometry = odometry_.stats();
  s.time_offset = fit_.estimate();
  return s;
}

}  // namespace rbpf
