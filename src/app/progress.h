// A one-line progress display on a terminal; silent when stderr is not a TTY.
#pragma once

#include <string>

#include "core/common/stopwatch.h"

namespace rbpf {

class Progress {
 public:
  explicit Progress(std::string label);
  ~Progress();
  // fraction in [0, 1]; redraws at most 5 times a second.
  void update(double fraction, size_t scans, size_t updates);
  void finish();

 private:
  std::string label_;
  bool enabled_;
  bool drawn_ = false;
  Stopwatch since_start_;
  double last_draw_s_ = 0.0;  // since_start_ at the latest draw
};

}  // namespace rbpf
