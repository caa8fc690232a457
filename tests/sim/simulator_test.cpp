// The simulator: determinism, file contents, the loop, odometry drift,
// option validation.
#include "sim/simulator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

#include "core/laser_scan.h"
#include "core/pose.h"
#include "io/carmen_parser.h"
#include "io/relations.h"
#include "io/trajectory_io.h"
#include "sim/world.h"

namespace rbpf {
namespace {

namespace fs = std::filesystem;

// A fresh directory per test, removed afterwards.
class SimulatorTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("rbpf_sim_" + std::string(info->name()) + "_" +
            std::to_string(std::chrono::steady_clock::now().time_since_epoch().count()));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  SimulationSummary run(const SimulatorOptions& o, const std::string& prefix = "sim") {
    return simulate(o, path(prefix + ".log"), path(prefix + ".gt"), path(prefix + ".rel"));
  }

  fs::path dir_;
};

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// All FLASER scans of a log, via the project's parser.
std::vector<LaserScan> read_scans(const std::string& path) {
  std::ifstream in(path);
  std::vector<LaserScan> scans;
  std::string line;
  while (std::getline(in, line)) {
    LaserScan scan;
    OdometryRecord odom;
    const CarmenLine r = parse_carmen_line(line, scan, odom);
    EXPECT_NE(r.kind, CarmenLineKind::Malformed) << r.error;
    if (r.kind == CarmenLineKind::Laser) scans.push_back(scan);
  }
  return scans;
}

SimulatorOptions short_run() {
  SimulatorOptions o;
  o.duration_s = 20.0;
  return o;
}

TEST_F(SimulatorTest, SameOptionsGiveByteIdenticalFiles) {
  SimulatorOptions o = short_run();
  o.seed = 42;
  run(o, "a");
  run(o, "b");
  for (const char* ext : {".log", ".gt", ".rel"}) {
    const std::string a = slurp(path(std::string("a") + ext));
    EXPECT_FALSE(a.empty()) << ext;
    EXPECT_EQ(a, slurp(path(std::string("b") + ext))) << ext;
  }
  o.seed = 43;
  run(o, "c");
  EXPECT_NE(slurp(path("a.log")), slurp(path("c.log")));
  EXPECT_EQ(slurp(path("a.gt")), slurp(path("c.gt")));  // noise never moves the robot
}

TEST_F(SimulatorTest, DefaultRunDrivesTheLoopAtLeastTwice) {
  const SimulatorOptions o;
  const SimulationSummary s = run(o);
  EXPECT_EQ(s.scans, 1501u);  // t = 0, 0.2, ..., 300 s
  EXPECT_DOUBLE_EQ(s.duration_s, 300.0);
  EXPECT_GT(s.path_length_m, 0.8 * o.speed_mps * o.duration_s);
  EXPECT_LT(s.path_length_m, o.speed_mps * o.duration_s);

  const std::vector<TimedPose> gt = read_trajectory(path("sim.gt"));
  ASSERT_EQ(gt.size(), s.scans);
  EXPECT_DOUBLE_EQ(gt.front().timestamp_s, 1000.0);
  EXPECT_NEAR(gt.back().timestamp_s, 1300.0, 1e-6);
  const Point2 start = make_world(o.world).route().front();
  EXPECT_NEAR(gt.front().pose.x, start.x, 1e-6);
  EXPECT_NEAR(gt.front().pose.y, start.y, 1e-6);
  // Returns to the start: within 0.5 m after having been more than 2 m away.
  int returns = 0;
  bool away = false;
  for (const TimedPose& p : gt) {
    const double d = std::hypot(p.pose.x - start.x, p.pose.y - start.y);
    if (d > 2.0) away = true;
    if (away && d < 0.5) {
      ++returns;
      away = false;
    }
  }
  EXPECT_GE(returns, 2);
  // The robot never scrapes a wall (0.5 m is the route's own clearance).
  const World world = make_world(o.world);
  double clearance = 1e9;
  for (const TimedPose& p : gt)
    for (int i = 0; i < 72; ++i)
      clearance = std::min(clearance, world.cast_ray({p.pose.x, p.pose.y}, i * kPi / 36, 30.0));
  EXPECT_GT(clearance, 0.4);
}

TEST_F(SimulatorTest, LogHasOneScanPerGroundTruthPose) {
  SimulatorOptions o = short_run();
  o.beams = 181;  // odd: 1 degree spacing, both ends included
  const SimulationSummary s = run(o);
  const std::vector<LaserScan> scans = read_scans(path("sim.log"));
  const std::vector<TimedPose> gt = read_trajectory(path("sim.gt"));
  ASSERT_EQ(scans.size(), s.scans);
  ASSERT_EQ(gt.size(), s.scans);
  EXPECT_EQ(s.scans, 101u);
  for (size_t k = 0; k < scans.size(); ++k) {
    EXPECT_EQ(scans[k].ranges_m.size(), 181u);
    EXPECT_NEAR(scans[k].timestamp_s, 1000.0 + 0.2 * static_cast<double>(k), 1e-6);
    EXPECT_NEAR(gt[k].timestamp_s, scans[k].timestamp_s, 1e-6);
  }
  EXPECT_NEAR(scans[0].angle_increment_rad, kPi / 180, 1e-9);  // read back at float precision
}

TEST_F(SimulatorTest, NoiselessRunReproducesTruth) {
  SimulatorOptions o = short_run();
  o.range_noise_m = 0.0;
  o.odom_trans_noise = o.odom_rot_per_trans = o.odom_rot_noise = 0.0;
  o.sensor_range_m = 8.0;
  run(o);
  const World world = make_world(o.world);
  const std::vector<LaserScan> scans = read_scans(path("sim.log"));
  const std::vector<TimedPose> gt = read_trajectory(path("sim.gt"));
  ASSERT_EQ(scans.size(), gt.size());
  size_t no_returns = 0;
  for (size_t k = 0; k < scans.size(); ++k) {
    const Pose2 &odo = scans[k].odometry, &tru = gt[k].pose;
    EXPECT_NEAR(odo.x, tru.x, 1e-5);
    EXPECT_NEAR(odo.y, tru.y, 1e-5);
    EXPECT_NEAR(normalize_angle(odo.theta - tru.theta), 0.0, 1e-5);
    // The simulator's own beam angles (the log's are rounded to float, and a
    // beam grazing a wall corner may hit or miss by that much).
    const double inc = o.beams % 2 == 0 ? kPi / o.beams : kPi / (o.beams - 1);
    for (size_t i = 0; i < scans[k].ranges_m.size(); ++i) {
      const double a = tru.theta - 0.5 * kPi + static_cast<double>(i) * inc;
      const double d = world.cast_ray({tru.x, tru.y}, a, o.sensor_range_m);
      const double expected = std::isinf(d) ? o.no_return_m : d;
      if (std::isinf(d)) ++no_returns;
      // Ranges are written with 2 decimals; poses with 6 perturb the beam slightly.
      EXPECT_NEAR(scans[k].ranges_m[i], expected, 0.02) << "scan " << k << " beam " << i;
    }
  }
  EXPECT_GT(no_returns, 0u);  // 8 m range: the corridor's far end reads no_return_m
}

TEST_F(SimulatorTest, OdometryDriftsButStaysUsable) {
  const SimulatorOptions o;
  const SimulationSummary s = run(o);
  const std::vector<LaserScan> scans = read_scans(path("sim.log"));
  const std::vector<TimedPose> gt = read_trajectory(path("sim.gt"));
  ASSERT_EQ(scans.size(), gt.size());
  // Per scan the odometry increment is close to the true one ...
  for (size_t k = 1; k < scans.size(); ++k) {
    const Pose2 du = between(scans[k - 1].odometry, scans[k].odometry);
    const Pose2 dt = between(gt[k - 1].pose, gt[k].pose);
    ASSERT_LT(std::hypot(du.x - dt.x, du.y - dt.y), 0.05) << "scan " << k;
    ASSERT_LT(std::abs(normalize_angle(du.theta - dt.theta)), 0.05) << "scan " << k;
  }
  // ... while the pose drifts: visibly, but by well under 10 % of the path.
  const Pose2 &odo = scans.back().odometry, &tru = gt.back().pose;
  const double drift = std::hypot(odo.x - tru.x, odo.y - tru.y);
  EXPECT_GT(drift, 0.05);
  EXPECT_LT(drift, 0.1 * s.path_length_m);
  EXPECT_LT(std::abs(normalize_angle(odo.theta - tru.theta)), 0.5);
}

TEST_F(SimulatorTest, RelationsAreTrueRelativePosesIncludingLoopClosures) {
  const SimulatorOptions o;
  const SimulationSummary s = run(o);
  const std::vector<TimedPose> gt = read_trajectory(path("sim.gt"));
  const std::vector<Relation> rels = read_relations(path("sim.rel"));
  ASSERT_EQ(rels.size(), s.relations);
  EXPECT_GT(rels.size(), 100u);
  std::map<long, Pose2> at;  // by timestamp in ms
  for (const TimedPose& p : gt) at[std::lround(p.timestamp_s * 1000)] = p.pose;
  size_t loops = 0;
  for (const Relation& r : rels) {
    ASSERT_LT(r.t1_s, r.t2_s);
    const auto a = at.find(std::lround(r.t1_s * 1000)), b = at.find(std::lround(r.t2_s * 1000));
    ASSERT_TRUE(a != at.end() && b != at.end()) << r.t1_s << " " << r.t2_s;
    const Pose2 d = between(a->second, b->second);
    EXPECT_NEAR(r.delta.x, d.x, 1e-5);
    EXPECT_NEAR(r.delta.y, d.y, 1e-5);
    EXPECT_NEAR(normalize_angle(r.delta.theta - d.theta), 0.0, 1e-5);
    if (r.t2_s - r.t1_s > 60.0) ++loops;
  }
  EXPECT_GT(loops, 10u);
}

TEST_F(SimulatorTest, SecondWorldRuns) {
  SimulatorOptions o = short_run();
  o.world = "corridor-loop";
  const SimulationSummary s = run(o);
  EXPECT_EQ(s.scans, 101u);
  EXPECT_EQ(read_scans(path("sim.log")).size(), 101u);
}

void expect_invalid(const SimulatorOptions& o, const std::string& must_mention,
                    const std::string& dir) {
  try {
    simulate(o, dir + "/x.log", dir + "/x.gt", dir + "/x.rel");
    ADD_FAILURE() << "expected std::invalid_argument mentioning " << must_mention;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(must_mention), std::string::npos) << e.what();
  }
}

TEST_F(SimulatorTest, InvalidOptionsThrowNamingTheOption) {
  const std::string d = dir_.string();
  SimulatorOptions o;
  o.world = "atlantis";
  expect_invalid(o, "office", d);
  o = {}, o.beams = 1, expect_invalid(o, "beams", d);
  o = {}, o.scan_rate_hz = 0.0, expect_invalid(o, "scan_rate_hz", d);
  o = {}, o.duration_s = -1.0, expect_invalid(o, "duration_s", d);
  o = {}, o.duration_s = std::nan(""), expect_invalid(o, "duration_s", d);
  o = {}, o.speed_mps = 0.0, expect_invalid(o, "speed_mps", d);
  o = {}, o.sensor_range_m = 0.0, expect_invalid(o, "sensor_range_m", d);
  o = {}, o.no_return_m = -1.0, expect_invalid(o, "no_return_m", d);
  o = {}, o.range_noise_m = -0.01, expect_invalid(o, "range_noise_m", d);
  o = {}, o.odom_trans_noise = -1.0, expect_invalid(o, "odom_trans_noise", d);
  o = {}, o.odom_rot_per_trans = -1.0, expect_invalid(o, "odom_rot_per_trans", d);
  o = {}, o.odom_rot_noise = -1.0, expect_invalid(o, "odom_rot_noise", d);
  EXPECT_FALSE(fs::exists(dir_ / "x.log"));  // validated before anything is written
}

TEST_F(SimulatorTest, UnwritablePathThrowsRuntimeError) {
  const std::string missing = path("no/such/dir/x");
  EXPECT_THROW(simulate(short_run(), missing + ".log", path("x.gt"), path("x.rel")),
               std::runtime_error);
  EXPECT_THROW(simulate(short_run(), path("x.log"), missing + ".gt", path("x.rel")),
               std::runtime_error);
}

}  // namespace
}  // namespace rbpf
