// LiveInput: laser and odometry from LCM, paired into LaserScans for the filter.
//
// A receive thread handles LCM and never waits for the filter. Which odometry
// each scan gets, how long it may wait for it, which scans are dropped and
// why, and the time offset fit are the policy of core/odometry/scan_pairing.h;
// LiveInput feeds it the decoded messages and the wall time (also every 20 ms
// while scans wait), and hands its ready scans to next(). Messages that do
// not decode, or fail the checks of input_decoder.h, are counted and ignored.
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "core/common/laser_scan.h"
#include "core/common/stopwatch.h"
#include "core/odometry/odometry_buffer.h"
#include "core/odometry/scan_pairing.h"
#include "core/odometry/time_offset_fit.h"
#include "lcm/input_decoder.h"

namespace lcm {
class LCM;
class ReceiveBuffer;
}

namespace rbpf {

// The transport's options; the pairing's (offset, waits, the odometry
// buffer, the offset fit) are the base, the only copy of their defaults.
struct LiveInputOptions : ScanPairingParams {
  std::string lcm_url;                  // "" : $LCM_DEFAULT_URL, else LCM's default
  std::string laser_channel = "LIDAR";  // bot_core.planar_lidar_t
  std::string odometry_channel = "POSE";  // bot_core.pose_t
  Pose2 laser_offset;                   // laser pose in the robot frame
  // How many received messages of each channel LCM holds for the receive
  // thread (LCM's default is 30: 30 ms of a 1 kHz odometry, which a receive
  // thread kept off a busy board's cores for that long would lose). Bounded:
  // a laser message is up to a few kB.
  int laser_queue_messages = 200;
  int odometry_queue_messages = 2000;
  // Called with every odometry message the buffer accepts, on the receive
  // thread, outside LiveInput's lock; it must not block (RobotPosePublisher).
  // `restarted`: the odometry's clock jumped and the stream began again here.
  std::function<void(const OdometryMessage&, bool restarted)> on_odometry;
};

// The pairing's counters (the base) and the transport's. `rejected` counts
// both: malformed or foreign messages of either channel, and the scans the
// pairing refused; `dropped`: scans dropped because the filter was busy.
struct LiveInputStats : ScanPairingStats {
  int64_t laser_messages = 0;     // decoded laser messages
  int64_t odometry_messages = 0;  // decoded odometry messages
  int64_t out_of_memory = 0;      // messages lost because decoding them ran out of memory
  std::string last_rejection;     // "CHANNEL: reason" of the latest rejected message
};

class LiveInput {
 public:
  // Subscribes and starts the receive thread. Throws std::runtime_error when
  // LCM cannot start on the URL.
  explicit LiveInput(const LiveInputOptions& options);
  ~LiveInput();  // stops the receive thread
  LiveInput(const LiveInput&) = delete;
  LiveInput& operator=(const LiveInput&) = delete;

  // The oldest waiting scan; false if none arrived within timeout_s.
  bool next(LaserScan& scan, double timeout_s);
  LiveInputStats stats() const;
  // A filter update of a scan from next(): its timestamp_s and the pose the
  // filter matched, for the time offset fit.
  void report_update(double timestamp_s, const Pose2& matched);

 private:
  // LCM's callbacks run inside its C library: no exception may leave them.
  // std::bad_alloc loses the message (counted); nothing else is thrown.
  void on_laser(const lcm::ReceiveBuffer* rbuf, const std::string& channel) noexcept;
  void on_odometry(const lcm::ReceiveBuffer* rbuf, const std::string& channel) noexcept;
  void handle_laser(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void handle_odometry(const lcm::ReceiveBuffer* rbuf, const std::string& channel);
  void count_out_of_memory() noexcept;
  void reject(const std::string& channel, const std::string& why);
  void receive_loop();
  // After a call into pairing_: its rejections counted as this channel's,
  // and next() woken when a scan is ready.
  void after_pairing();
  double wall_s() const;  // the wall time the pairing's waits count in

  LiveInputOptions options_;
  // Before lcm_: its parameter checks come before LCM starts.
  ScanPairing pairing_;
  std::unique_ptr<lcm::LCM> lcm_;
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  LiveInputStats stats_;  // the transport's counters; the pairing's are added by stats()
  int64_t pairing_rejected_ = 0;  // the pairing's rejections counted in stats_ so far
  Stopwatch wall_;  // the pairing's wall time: seconds since LiveInput started
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace rbpf
