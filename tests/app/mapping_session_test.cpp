// MappingSession when the filter runs out of memory: with failing_new.h's
// operator new, an update that fails (on the calling thread or inside a
// parallel region) makes process() return false; finish() still writes the
// map, the trajectory up to the scan before and summary.json, then throws
// naming where the run stopped.
#include "app/mapping_session.h"
#include "core/slam_config.h"

#include <gtest/gtest.h>

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <new>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "../core/failing_new.h"
#include "../core/room_world.h"
#include "../io/io_test_util.h"

namespace rbpf {
namespace {

using test::g_allocations_left;

SlamConfig session_config() {
  SlamConfig c;
  c.particles = 64;
  c.threads = 2;
  c.max_range_m = 20.0;
  c.usable_range_m = 20.0;
  c.linear_update_m = 0.99;  // an update every 5th scan
  return c;
}

size_t lines_of(const std::string& path) {
  std::ifstream in(path);
  size_t n = 0;
  for (std::string line; std::getline(in, line);) ++n;
  return n;
}

// Runs scans 0..9, then scan 10 (an update) with the k-th allocation failing.
void expect_outputs_after_failing_at(long k) {
  test::TempDir dir;
  const std::vector<LaserScan> scans = test::straight_run(12, 0.2, 180);
  MappingSession session(session_config(), nullptr, "room");
  for (size_t i = 0; i < 10; ++i) ASSERT_TRUE(session.process(scans[i]));
  g_allocations_left = k;
  const bool went_on = session.process(scans[10]);
  g_allocations_left = -1;
  ASSERT_FALSE(went_on) << "k = " << k;
  EXPECT_EQ(0u, session.out_of_memory().rfind("scan 11 (64 particles, RSS ", 0))
      << session.out_of_memory();
  EXPECT_EQ(1u, session.filter().particles().size());  // the rest released
  EXPECT_THROW(session.process(scans[11]), std::logic_error);

  try {
    session.finish(dir.path().string(), nlohmann::json{{"read", 11}});
    ADD_FAILURE() << "finish() did not report the failure";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(std::string::npos, what.find("out of memory at scan 11 ")) << what;
    EXPECT_NE(std::string::npos, what.find("--memory-budget")) << what;
  }
  EXPECT_EQ(10u, lines_of(dir.file("trajectory.txt")));
  EXPECT_GT(lines_of(dir.file("map.pgm")), 0u);
  const nlohmann::json summary = nlohmann::json::parse(test::read_bytes(dir.file("summary.json")));
  EXPECT_EQ(session.out_of_memory(), summary["out_of_memory"].get<std::string>());
  EXPECT_EQ(1u, summary["filter"]["particles_final"].get<size_t>());
  EXPECT_TRUE(summary["map_written"].get<bool>());
}

TEST(MappingSessionTest, OutOfMemoryOnTheCallingThreadWritesWhatWasMapped) {
  expect_outputs_after_failing_at(0);  // the update's first allocation: its copy of the scan
}

TEST(MappingSessionTest, OutOfMemoryInsideTheParallelStepsWritesWhatWasMapped) {
  // Count the allocations of the same update, then fail one in its middle
  // (the matching and map copies, on two threads).
  const std::vector<LaserScan> scans = test::straight_run(11, 0.2, 180);
  MappingSession session(session_config(), nullptr, "room");
  for (size_t i = 0; i < 10; ++i) session.process(scans[i]);
  g_allocations_left = 1000000000L;
  ASSERT_TRUE(session.process(scans[10]));
  const long total = 1000000000L - g_allocations_left.exchange(-1);
  ASSERT_GT(total, 20);
  for (long k : {total / 3, total / 2, 2 * total / 3}) expect_outputs_after_failing_at(k);
}

// Rendering the map makes the largest allocations (the room's grid: 203 x 203
// cells of 4 B, 165 kB): when it fails, trajectory.txt and summary.json are
// still written and the error says so.
TEST(MappingSessionTest, OutOfMemoryRenderingTheMapStillWritesTheSummary) {
  test::TempDir dir;
  MappingSession session(session_config(), nullptr, "room");
  for (const LaserScan& s : test::straight_run(6, 0.2, 180)) ASSERT_TRUE(session.process(s));
  test::g_fail_from_bytes = 100000;
  std::string what;
  try {
    session.finish(dir.path().string(), nlohmann::json{{"read", 6}});
  } catch (const std::runtime_error& e) {
    what = e.what();
  }
  test::g_fail_from_bytes = SIZE_MAX;
  EXPECT_NE(std::string::npos, what.find("out of memory rendering the map (about ")) << what;
  EXPECT_NE(std::string::npos, what.find("wrote trajectory.txt and summary.json")) << what;
  EXPECT_EQ(6u, lines_of(dir.file("trajectory.txt")));
  EXPECT_FALSE(std::filesystem::exists(dir.file("map.pgm")));
  const nlohmann::json summary = nlohmann::json::parse(test::read_bytes(dir.file("summary.json")));
  EXPECT_FALSE(summary["map_written"].get<bool>());
  EXPECT_TRUE(summary["out_of_memory"].is_null());
}

TEST(MappingSessionTest, ARunThatDidNotFailSaysNull) {
  test::TempDir dir;
  MappingSession session(session_config(), nullptr, "room");
  for (const LaserScan& s : test::straight_run(6, 0.2, 180)) ASSERT_TRUE(session.process(s));
  EXPECT_TRUE(session.out_of_memory().empty());
  session.finish(dir.path().string(), nlohmann::json{{"read", 6}});
  const nlohmann::json summary = nlohmann::json::parse(test::read_bytes(dir.file("summary.json")));
  EXPECT_TRUE(summary["out_of_memory"].is_null());
  EXPECT_EQ(6u, lines_of(dir.file("trajectory.txt")));
}

}  // namespace
}  // namespace rbpf
