// RobotPosePublisher: the corrected robot pose at the odometry's rate, for a
// navigation stack (core/odometry/corrected_odometry.h says how it is corrected).
//
// Every odometry message LiveInput accepts is moved by the latest filter
// correction and published as rbpf_lcm.pose_estimate_t on its channel
// (RBPF_ROBOT_POSE by default), stamped with the odometry message's utime,
// `update` naming the filter update the correction comes from. Nothing is
// published before the first update. on_odometry() runs on LiveInput's
// receive thread and set_correction() on the mapping thread: the correction
// is guarded by a mutex, and this publisher has its own LCM instance.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>

#include "core/odometry/corrected_odometry.h"
#include "lcm/input_decoder.h"

namespace lcm {
class LCM;
}

namespace rbpf {

class RobotPosePublisher {
 public:
  // Throws std::runtime_error when LCM cannot start on the URL.
  RobotPosePublisher(const std::string& lcm_url, std::string channel, const MotionNoise& noise);
  ~RobotPosePublisher();
  RobotPosePublisher(const RobotPosePublisher&) = delete;
  RobotPosePublisher& operator=(const RobotPosePublisher&) = delete;

  void set_correction(int update, const PoseWithCovariance& map_pose, const Pose2& odometry);
  // Publishes `m` corrected; a failed publish is counted, never thrown.
  // `restarted` (the odometry's clock jumped: LiveInputOptions::on_odometry)
  // drops the correction, which belongs to the old stream, until the next
  // update sets one.
  void on_odometry(const OdometryMessage& m, bool restarted) noexcept;

  int64_t published() const { return published_; }
  int64_t failed() const { return failed_; }
  const std::string& channel() const { return channel_; }

 private:
  std::unique_ptr<lcm::LCM> lcm_;
  std::string channel_;
  std::mutex mutex_;
  CorrectedOdometry corrected_;
  std::atomic<int64_t> published_{0}, failed_{0};
};

}  // namespace rbpf
