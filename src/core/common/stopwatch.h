// Stopwatch: the wall time since it started, in seconds, on the steady clock
// (which never jumps back, unlike the system clock). Timings only: nothing
// the filter computes may depend on it.
#pragma once

#include <chrono>

namespace rbpf {

class Stopwatch {
 public:
  using Clock = std::chrono::steady_clock;

  Stopwatch() : start_(Clock::now()) {}

  // Seconds since the start (construction or the latest restart or lap).
  double seconds() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }
  void restart() { start_ = Clock::now(); }
  // seconds(), and a restart at the same instant: consecutive laps add up to
  // the time since the first started.
  double lap() {
    const Clock::time_point now = Clock::now();
    const double s = std::chrono::duration<double>(now - start_).count();
    start_ = now;
    return s;
  }
  Clock::time_point started() const { return start_; }

 private:
  Clock::time_point start_;
};

}  // namespace rbpf
