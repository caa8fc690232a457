#include "lcm/live_input.h"

#include <chrono>
#include <new>
#include <stdexcept>

#include <lcm/lcm-cpp.hpp>

namespace rbpf {

LiveInput::LiveInput(const LiveInputOptions& options)
    : options_(options),
      pairing_(options),
      lcm_(std::make_unique<lcm::LCM>(options.lcm_url)) {
  if (!lcm_->good())
    throw std::runtime_error("LCM cannot start on '" +
                             (options.lcm_url.empty() ? std::string("the default URL") : options.lcm_url) + "'");
  lcm_->subscribe(options_.laser_channel, &LiveInput::on_laser, this)
      ->setQueueCapacity(options_.laser_queue_messages);
  lcm_->subscribe(options_.odometry_channel, &LiveInput::on_odometry, this)
      ->setQueueCapacity(options_.odometry_queue_messages);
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
    if (pairing_.has_waiting()) {
      pairing_.expire(wall_s());
      after_pairing();
    }
  }
}

double LiveInput::wall_s() const {
  return wall_.seconds();
}

void LiveInput::after_pairing() {
  const int64_t rejected = pairing_.rejected();
  if (rejected != pairing_rejected_) {
    stats_.rejected += rejected - pairing_rejected_;
    pairing_rejected_ = rejected;
    stats_.last_rejection = options_.laser_channel + ": " + pairing_.last_problem();
  }
  if (pairing_.has_ready()) ready_.notify_one();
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
    inserted = pairing_.add_odometry(seconds_of(m.utime), m.pose, wall_s());
    if (inserted == OdometryInsert::kBackwards) return;
    after_pairing();
  }
  if (options_.on_odometry) options_.on_odometry(m, inserted == OdometryInsert::kClockJump);
}

void LiveInput::handle_laser(const lcm::ReceiveBuffer* rbuf, const std::string& channel) {
  LidarMessage m;
  const std::string why = decode_planar_lidar(rbuf->data, rbuf->data_size, m);
  std::lock_guard<std::mutex> lock(mutex_);
  if (!why.empty()) return reject(channel, why);
  ++stats_.laser_messages;
  LaserScan scan;
  scan.laser_offset = options_.laser_offset;
  scan.start_angle_rad = m.start_angle_rad;
  scan.angle_increment_rad = m.angle_increment_rad;
  scan.ranges_m = std::move(m.ranges_m);
  pairing_.add_scan(std::move(scan), seconds_of(m.utime), wall_s());
  after_pairing();
}

bool LiveInput::next(LaserScan& scan, double timeout_s) {
  std::unique_lock<std::mutex> lock(mutex_);
  if (!ready_.wait_for(lock, std::chrono::duration<double>(timeout_s), [this] { return pairing_.has_ready(); }))
    return false;
  return pairing_.take(scan);
}

LiveInputStats LiveInput::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  LiveInputStats s = stats_;
  const int64_t rejected = s.rejected;  // the transport's, the pairing's among them
  static_cast<ScanPairingStats&>(s) = pairing_.stats();
  s.rejected = rejected;
  return s;
}

void LiveInput::report_update(double timestamp_s, const Pose2& matched) {
  std::lock_guard<std::mutex> lock(mutex_);
  pairing_.report_update(timestamp_s, matched);
}

}  // namespace rbpf
