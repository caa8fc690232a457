#include "lcm/live_input.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <new>
#include <stdexcept>

#include <lcm/lcm-cpp.hpp>

namespace rbpf {

namespace {

// Scans waiting for odometry: at 40 Hz and the default 0.2 s wait, 8. This
// bounds a laser whose odometry stopped.
constexpr size_t kMaxWaitingScans = 64;
// The fit's odometry history at most (at 100 Hz, 2.8 hours): bounds it when
// the filter falls that far behind a replay.
constexpr size_t kMaxFitOdometry = 1000000;

OdometryBufferParams fit_odometry_params(OdometryBufferParams p) {
  p.span_s = 1e9;  // trimmed by need instead
  return p;
}

}  // namespace

LiveInput::LiveInput(const LiveInputOptions& options)
    : options_(options),
      lcm_(std::make_unique<lcm::LCM>(options.lcm_url)),
      odometry_(options.odometry),
      fit_odometry_(fit_odometry_params(options.odometry)),
      fit_(options.time_offset_fit) {
  if (!std::isfinite(options_.laser_time_offset_s) || std::fabs(options_.laser_time_offset_s) > 10.0)
    throw std::invalid_argument("LiveInput: laser_time_offset_s must be finite and within 10 s");
  if (!std::isfinite(options_.odometry_wait_s) || options_.odometry_wait_s < 0 || options_.odometry_wait_s > 10.0)
    throw std::invalid_argument("LiveInput: odometry_wait_s must be in [0, 10] s");
  if (!lcm_->good())
    throw std::runtime_error("LCM cannot start on '" +
                             (options.lcm_url.empty() ? std::string("the default URL") : options.lcm_url) + "'");
  if (options_.max_pending == 0) throw std::invalid_argument("LiveInput: max_pending must be >= 1");
  lcm_->subscribe(options_.laser_channel, &LiveInput::on_laser, this);
  lcm_->subscribe(options_.odometry_channel, &LiveInput::on_odometry, this);
  thread_ = std::thread([this] { receive_loop(); });
}

LiveInput::~LiveInput() {
  stop_ = true;
  if (thread_.joinable()) thread_.join();
}

void LiveInput::receive_loop() {
  while (!stop_) {
    // 20 ms: how late a scan whose wait ran out is paired (or dropped) at most.
    if (lcm_->handleTimeout(20) < 0) {  // the provider failed (or a file:// log ended)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    std::lock_guard<std::mutex> lock(mutex_);
    if (!waiting_.empty()) pair_waiting(std::chrono::steady_clock::now());
  }
}

void LiveInput::reject(const std::string& channel, const std::string& why) {
  ++stats_.rejected;
  stats_.last_rejection = channel + ": " + why;
}

void LiveInput::count_out_of_memory() noexcept {
  std::lock_guard<std::mutex> lock(mutex_);
  ++stats_.out_of_memory;
}

void LiveInput::on_odometry(const lcm::ReceiveBuffer* rbuf, const std::string& channel) noexcept {
  try {
    handle_odometry(rbuf, channel);
  } catch (const std::bad_alloc&) {
    count_out_of_memory();
  }
}

void LiveInput::on_laser(const lcm::ReceiveBuffer* rbuf, const std::string& channel) noexcept {
  try {
    handle_laser(rbuf, channel);
  } catch (const std::bad_alloc&) {
    count_out_of_memory();
  }
}

void LiveInput::handle_odometry(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
  OdometryMessage m;
  const std::string why = decode_pose(rbuf->data, rbuf->data_size, m);
  OdometryInsert inserted;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!why.empty()) return reject(channel, why);
    ++stats_.odometry_messages;
    inserted = odometry_.insert(seconds_of(m.utime), m.pose);
    if (inserted == OdometryInsert::kBackwards) return;
    fit_odometry_.insert(seconds_of(m.utime), m.pose);  // the same messages: the same verdict
    pair_waiting(std::chrono::steady_clock::now());
    fit_.evaluate(fit_odometry_);
    trim_fit_odometry();
  }
  if (options_.on_odometry) options_.on_odometry(m, inserted == OdometryInsert::kClockJump);
}

void LiveInput::trim_fit_odometry() {
  // Still needed: the odometry around every scan that may yet be reported
  // (the one handed out last, those pending or waiting, and the updates the
  // fit waits on), and around any scan to come (one span back from the newest).
  double needed = fit_odometry_.newest_s() - options_.odometry.span_s;
  needed = std::min(needed, fit_.oldest_waiting_s());
  if (handed_out_) needed = std::min(needed, handed_out_s_);
  if (!pending_.empty()) needed = std::min(needed, pending_.front().timestamp_s);
  if (!waiting_.empty()) needed = std::min(needed, waiting_.front().scan.timestamp_s);
  fit_odometry_.forget_before(needed - options_.time_offset_fit.max_offset_s);
  fit_odometry_.keep_newest(kMaxFitOdometry);
}

void LiveInput::enqueue(LaserScan&& scan) {
  // With its odometry: what the filter would drop silently is rejected here, with the reason.
  if (const char* problem = scan_input_problem(scan)) return reject(options_.laser_channel, problem);
  if (pending_.size() >= options_.max_pending) {
    pending_.pop_front();
    ++stats_.dropped;
  }
  pending_.push_back(std::move(scan));
  ready_.notify_one();
}

void LiveInput::pair_waiting(std::chrono::steady_clock::time_point now_wall) {
  while (!waiting_.empty()) {
    WaitingScan& w = waiting_.front();
    const OdometryAt q = odometry_.at(w.scan.timestamp_s);
    const bool waited_out = now_wall >= w.deadline || waiting_.size() > kMaxWaitingScans;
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
      enqueue(std::move(w.scan));
    }
    waiting_.pop_front();
  }
}

void LiveInput::handle_laser(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
  LidarMessage m;
  const std::string why = decode_planar_lidar(rbuf->data, rbuf->data_size, m);
  std::lock_guard<std::mutex> lock(mutex_);
  if (!why.empty()) return reject(channel, why);
  ++stats_.laser_messages;
  LaserScan scan;
  scan.timestamp_s = seconds_of(m.utime) + options_.laser_time_offset_s;
  scan.laser_offset = options_.laser_offset;
  scan.start_angle_rad = m.start_angle_rad;
  scan.angle_increment_rad = m.angle_increment_rad;
  scan.ranges_m = std::move(m.ranges_m);
  // The same checks as enqueue(), before the scan waits (its odometry is 0 until paired).
  if (const char* problem = scan_input_problem(scan)) return reject(channel, problem);
  if (have_laser_time_) {
    const double step = scan.timestamp_s - last_laser_time_s_;
    if (step < -options_.odometry.clock_jump_s) {
      ++stats_.laser_clock_jumps;  // the laser's clock was reset: start again from here
    } else if (step <= 0) {
      ++stats_.laser_backwards;
      return;
    }
  }
  have_laser_time_ = true;
  last_laser_time_s_ = scan.timestamp_s;
  if (options_.pairing == OdometryPairing::kLatest) {
    if (odometry_.empty()) {
      ++stats_.without_odometry;
      return;
    }
    scan.odometry = odometry_.at(odometry_.newest_s()).pose;
    return enqueue(std::move(scan));
  }
  const auto now = std::chrono::steady_clock::now();
  const auto wait = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(options_.odometry_wait_s));
  waiting_.push_back({std::move(scan), now + wait});
  pair_waiting(now);
}

bool LiveInput::next(LaserScan& scan, double timeout_s) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (!ready_.wait_for(lock, std::chrono::duration<double>(timeout_s), [this] { return !pending_.empty(); }))
    return false;
  scan = std::move(pending_.front());
  pending_.pop_front();
  handed_out_ = true;
  handed_out_s_ = scan.timestamp_s;
  return true;
}

LiveInputStats LiveInput::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  LiveInputStats s = stats_;
  s.odometry = odometry_.stats();
  s.time_offset = fit_.estimate();
  return s;
}

void LiveInput::report_update(double timestamp_s, const Pose2& matched) {
  std::lock_guard<std::mutex> lock(mutex_);
  fit_.add_update(timestamp_s, matched);
  fit_.evaluate(fit_odometry_);
}

}  // namespace rbpf
