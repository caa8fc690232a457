// LiveInput: laser and odometry from LCM, paired into LaserScans for the filter.
//
// A receive thread handles LCM and never waits for the filter. Odometry goes
// into an OdometryBuffer; each laser message, at its time t = utime +
// laser_time_offset_s, gets the odometry interpolated at t (core/odometry/odometry_buffer.h).
// A scan newer than the newest odometry waits for the next message, at most
// odometry_wait_s of wall time; then it is extrapolated if it lies within
// max_extrapolation_s of the newest, else dropped. Scans older than the
// buffer, inside an odometry gap or stamped before the previous scan are
// dropped too; each reason has its counter. (pairing = kLatest is the older
// rule, each scan with the latest odometry message, kept for comparison.)
// Paired scans are queued; when max_pending are already waiting (an update is
// still running as the next scans arrive), the oldest is dropped and counted,
// GMapping's "skipped steps". Messages that do not decode, or fail the checks
// of input_decoder.h, are counted and ignored.
//
// report_update() hands back the filter's matches, from which a TimeOffsetFit
// estimates the offset that would explain them best (stats().time_offset).
#pragma once

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "core/common/laser_scan.h"
#include "core/odometry/odometry_buffer.h"
#include "core/odometry/time_offset_fit.h"
#include "lcm/input_decoder.h"

namespace lcm {
class LCM;
class ReceiveBuffer;
}

namespace rbpf {

enum class OdometryPairing { kInterpolate, kLatest };

struct LiveInputOptions {
  std::string lcm_url;                  // "" : $LCM_DEFAULT_URL, else LCM's default
  std::string laser_channel = "LIDAR";  // bot_core.planar_lidar_t
  std::string odometry_channel = "POSE";  // bot_core.pose_t
  size_t max_pending = 1;               // scans waiting for the filter
  Pose2 laser_offset;                   // laser pose in the robot frame
  OdometryPairing pairing = OdometryPairing::kInterpolate;
  double laser_time_offset_s = 0.0;     // a scan's time on the odometry's clock is utime + this
  double odometry_wait_s = 0.2;         // wall time a scan may wait for odometry after it
  OdometryBufferParams odometry;
  TimeOffsetFitParams time_offset_fit;
  // Called with every odometry message the buffer accepts, on the receive
  // thread, outside LiveInput's lock; it must not block (RobotPosePublisher).
  // `restarted`: the odometry's clock jumped and the stream began again here.
  std::function<void(const OdometryMessage&, bool restarted)> on_odometry;
};

struct LiveInputStats {
  int64_t laser_messages = 0;     // decoded laser messages
  int64_t odometry_messages = 0;  // decoded odometry messages
  int64_t rejected = 0;           // malformed or foreign messages, both channels
  int64_t without_odometry = 0;   // laser before any odometry: not usable
  int64_t older_than_odometry = 0;  // dropped: before the oldest buffered odometry
  int64_t in_odometry_gap = 0;      // dropped: between odometry messages over max_gap_s apart
  int64_t odometry_timeout = 0;     // dropped: no odometry after it within odometry_wait_s
  int64_t laser_backwards = 0;      // dropped: stamped at or before the previous scan
  int64_t laser_clock_jumps = 0;    // laser stamps that went back more than clock_jump_s (kept)
  int64_t extrapolated = 0;         // paired past the newest odometry (within the bound)
  OdometryBufferStats odometry;     // backwards, gaps and clock jumps of the odometry stream
  TimeOffsetEstimate time_offset;   // d: laser_time_offset_s + d fits the matches best
  int64_t dropped = 0;            // scans dropped because the filter was busy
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
  // Pairs the waiting scans that can be paired now, in order; with
  // `now_wall` past a scan's deadline it is extrapolated or dropped.
  void pair_waiting(std::chrono::steady_clock::time_point now_wall);
  void enqueue(LaserScan&& scan);
  void trim_fit_odometry();

  LiveInputOptions options_;
  std::unique_ptr<lcm::LCM> lcm_;
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  struct WaitingScan {
    LaserScan scan;  // odometry not set yet
    std::chrono::steady_clock::time_point deadline;
  };
  std::deque<WaitingScan> waiting_;  // in time order
  std::deque<LaserScan> pending_;
  LiveInputStats stats_;
  OdometryBuffer odometry_;
  // The fit's odometry: the same messages, kept as long as an update may
  // still be reported for them (trimmed by trim_fit_odometry), so that the
  // fit does not depend on how far behind the filter runs.
  OdometryBuffer fit_odometry_;
  TimeOffsetFit fit_;
  bool handed_out_ = false;
  double handed_out_s_ = 0.0;  // the time of the scan next() returned last
  bool have_laser_time_ = false;
  double last_laser_time_s_ = 0.0;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace rbpf
