// parallel_for: every index runs once for any schedule and thread count, and
// an exception thrown inside the parallel region reaches the caller instead of
// terminating the program.
#include "core/common/parallel_for.h"

#include <gtest/gtest.h>

#include <new>
#include <stdexcept>
#include <string>
#include <vector>

namespace rbpf {
namespace {

TEST(ParallelForTest, EveryIndexRunsOnceForAnyScheduleAndThreadCount) {
  for (Schedule schedule : {Schedule::kStatic, Schedule::kDynamic})
    for (int threads : {1, 2, 4})
      for (bool parallel : {false, true}) {
        std::vector<int> runs(37, 0);  // each index writes only its own slot
        parallel_for(37, threads, parallel, schedule, [&](int i) { runs[static_cast<size_t>(i)] += 1; });
        EXPECT_EQ(std::vector<int>(37, 1), runs) << threads << " threads";
      }
}

TEST(ParallelForTest, NothingRunsForZeroIndicesOrThreads) {
  int runs = 0;
  parallel_for(0, 4, true, Schedule::kStatic, [&](int) { ++runs; });
  EXPECT_EQ(0, runs);
  parallel_for(3, 0, true, Schedule::kDynamic, [&](int) { ++runs; });  // 0 threads: one
  EXPECT_EQ(3, runs);
}

TEST(ParallelForTest, AnExceptionInTheRegionReachesTheCaller) {
  for (Schedule schedule : {Schedule::kStatic, Schedule::kDynamic})
    for (int threads : {1, 2, 4}) {
      try {
        parallel_for(100, threads, true, schedule, [&](int i) {
          if (i == 42) throw std::runtime_error("index 42");
        });
        ADD_FAILURE() << "no exception";
      } catch (const std::runtime_error& e) {
        EXPECT_EQ(std::string("index 42"), e.what());
      }
    }
}

TEST(ParallelForTest, BadAllocKeepsItsType) {
  EXPECT_THROW(parallel_for(8, 2, true, Schedule::kStatic,
                            [](int i) {
                              if (i == 7) throw std::bad_alloc();
                            }),
               std::bad_alloc);
}

// In order (serial), the first exception stops the loop: later indices are
// skipped, and the one rethrown is the lowest that threw.
TEST(ParallelForTest, SeriallyTheFirstExceptionStopsTheLoop) {
  std::vector<int> ran;
  try {
    parallel_for(10, 4, false, Schedule::kStatic, [&](int i) {
      ran.push_back(i);
      if (i == 3 || i == 6) throw std::runtime_error("index " + std::to_string(i));
    });
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string("index 3"), e.what());
  }
  EXPECT_EQ((std::vector<int>{0, 1, 2, 3}), ran);
}

// In parallel, whichever index threw, one of the exceptions thrown comes out.
TEST(ParallelForTest, InParallelOneOfTheExceptionsComesOut) {
  for (int round = 0; round < 20; ++round) {
    try {
      parallel_for(64, 4, true, Schedule::kStatic, [](int i) {
        if (i % 16 == 5) throw std::runtime_error("index " + std::to_string(i));
      });
      ADD_FAILURE() << "no exception";
    } catch (const std::runtime_error& e) {
      const std::string what = e.what();
      EXPECT_TRUE(what == "index 5" || what == "index 21" || what == "index 37" || what == "index 53") << what;
    }
  }
}

}  // namespace
}  // namespace rbpf
