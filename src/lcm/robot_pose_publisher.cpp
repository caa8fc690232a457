#include "lcm/robot_pose_publisher.h"

#include <stdexcept>

#include <lcm/lcm-cpp.hpp>

#include "rbpf_lcm/pose_estimate_t.hpp"

namespace rbpf {

RobotPosePublisher::RobotPosePublisher(const std::string& lcm_url, std::string channel, const MotionNoise& noise)
    : lcm_(std::make_unique<lcm::LCM>(lcm_url)), channel_(std::move(channel)), corrected_(noise) {
  if (!lcm_->good())
    throw std::runtime_error("LCM cannot start on '" + (lcm_url.empty() ? std::string("the default URL") : lcm_url) +
                             "' for " + channel_);
}

RobotPosePublisher::~RobotPosePublisher() = default;

void RobotPosePublisher::set_correction(int update, const PoseWithCovariance& map_pose, const Pose2& odometry) {
  std::lock_guard<std::mutex> lock(mutex_);
  corrected_.set_correction(update, map_pose, odometry);
}

void RobotPosePublisher::on_odometry(const OdometryMessage& m, bool restarted) noexcept {
  rbpf_lcm::pose_estimate_t msg;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (restarted) corrected_.clear();
    if (!corrected_.has_correction()) return;
    const PoseWithCovariance p = corrected_.at(m.pose);
    msg.utime = m.utime;
    msg.update = corrected_.update();
    msg.x_m = p.pose.x;
    msg.y_m = p.pose.y;
    msg.theta_rad = p.pose.theta;
    for (int i = 0; i < 9; ++i) msg.covariance[i] = p.covariance[static_cast<size_t>(i)];
  }
  int rc = -1;
  try {
    rc = lcm_->publish(channel_, &msg);
  } catch (...) {  // LCM's C++ wrapper may allocate; nothing may leave a receive callback
  }
  if (rc == 0) {
    ++published_;
  } else {
    ++failed_;
  }
}

}  // namespace rbpf
