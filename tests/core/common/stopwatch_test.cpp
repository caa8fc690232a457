// Stopwatch against sleeps: a sleep of d makes at least d pass (the steady
// clock never runs back), and a lap starts the next one at its own instant.
#include "core/common/stopwatch.h"

#include <chrono>
#include <thread>

#include <gtest/gtest.h>

namespace rbpf {
namespace {

TEST(StopwatchTest, CountsTheSecondsSinceItStarted) {
  const Stopwatch watch;
  const double before = watch.seconds();
  EXPECT_GE(before, 0.0);
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_GE(watch.seconds(), before + 0.02);
}

TEST(StopwatchTest, RestartAndLapStartAgain) {
  // 100 ms sleeps: the checks below fail only if the thread is held up that long.
  Stopwatch watch;
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  const double first = watch.lap();
  EXPECT_GE(first, 0.1);
  EXPECT_LT(watch.seconds(), first);  // counted from the lap, not from the start
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  watch.restart();
  EXPECT_LT(watch.seconds(), 0.1);
}

TEST(StopwatchTest, StartedIsTheInstantSecondsCountsFrom) {
  Stopwatch watch;
  const Stopwatch::Clock::time_point t0 = watch.started();
  std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const Stopwatch::Clock::time_point t1 = Stopwatch::Clock::now();
  const double s = watch.seconds();
  EXPECT_GE(s, std::chrono::duration<double>(t1 - t0).count());
  watch.restart();
  EXPECT_GE(watch.started(), t1);
}

}  // namespace
}  // namespace rbpf
