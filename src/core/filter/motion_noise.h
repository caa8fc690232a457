// MotionNoise: the odometry motion model's noise parameters (core/filter/motion_model.h),
// the only copy of their defaults; SlamConfig takes its own from here.
#pragma once

namespace rbpf {

struct MotionNoise {
  double srr = 0.1;
  double srt = 0.2;
  double str = 0.1;
  double stt = 0.2;
};

}  // namespace rbpf
