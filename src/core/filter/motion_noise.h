// MotionNoise: the odometry motion model's noise coefficients (core/filter/motion_model.h),
// GMapping's srr, srt, str, stt; the only copy of their defaults.
#pragma once

namespace rbpf {

struct MotionNoise {
  double srr = 0.1;
  double srt = 0.2;
  double str = 0.1;
  double stt = 0.2;
};

}  // namespace rbpf
