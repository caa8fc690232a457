// The simulator: determinism, file contents, the loop, odometry drift,
// option validation.
#include "sim/simulator.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <cstdint>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>
#include <utility>
#include <vector>

#include "core/common/laser_scan.h"
#include "core/common/pose.h"
#include "io/log/carmen_parser.h"
#include "io/eval/relations.h"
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

// FNV-1a of a file's bytes.
uint64_t fnv1a(const std::string& path) {
  uint64_t h = 0xcbf29ce484222325ULL;
  for (unsigned char c : slurp(path)) h = (h ^ c) * 0x100000001b3ULL;
  return h;
}

// The files of a 20 s run at the default options, as the simulator wrote them
// before the drift options (odom_rot_bias_per_m, odom_scale_error,
// turn_loss_*) existed: at their defaults they must change nothing, not even
// which random numbers are drawn. (The logs are byte-identical on x86-64,
// armhf and aarch64, docs/BOARDS.md.) A deliberate change of the output
// format or of the default model updates these values.
TEST_F(SimulatorTest, DefaultOptionsWriteTheRecordedFiles) {
  struct Expected {
    const char* world;
    uint64_t log, gt, rel;
  };
  for (const Expected& e : {Expected{"office", 0x5a61ca54d22e2571ULL, 0x7d516267c167277bULL,
                                     0x26f042922444addeULL},
                            Expected{"corridor-loop", 0x4faebf8e7bda31b2ULL,
                                     0xf35df98dd43eae48ULL, 0x26cda1c2a513b352ULL}}) {
    SimulatorOptions o = short_run();
    o.world = e.world;
    run(o, e.world);
    const std::string changed = std::string(e.world) + ": the default output changed";
    EXPECT_EQ(fnv1a(path(std::string(e.world) + ".log")), e.log) << changed << " (log)";
    EXPECT_EQ(fnv1a(path(std::string(e.world) + ".gt")), e.gt) << changed << " (ground truth)";
    EXPECT_EQ(fnv1a(path(std::string(e.world) + ".rel")), e.rel) << changed << " (relations)";
  }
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

// All ODOM lines of a log, in file order.
std::vector<OdometryRecord> read_odometry(const std::string& path) {
  std::ifstream in(path);
  std::vector<OdometryRecord> records;
  std::string line;
  while (std::getline(in, line)) {
    LaserScan scan;
    OdometryRecord odom;
    if (parse_carmen_line(line, scan, odom).kind == CarmenLineKind::Odometry) records.push_back(odom);
  }
  return records;
}

// The odometry stream: every period, in order, from 0.1 s before the first
// scan to one scan interval after the last; at phase 0 every fifth line falls
// on a 10 Hz scan's time and must carry that scan's own odometry.
TEST_F(SimulatorTest, OdometryStreamHasEveryLineAndAgreesWithTheScans) {
  SimulatorOptions o;
  o.duration_s = 60.0;  // past 1024.2 s, where the two ways of computing a step's end first disagreed
  o.scan_rate_hz = 10.0;
  o.odom_rate_hz = 50.0;
  o.odom_phase_s = 0.0;
  run(o);
  const std::vector<OdometryRecord> odom = read_odometry(path("sim.log"));
  const std::vector<LaserScan> scans = read_scans(path("sim.log"));
  // 999.9 .. 1060.1 s every 20 ms.
  ASSERT_EQ(odom.size(), 3011u);
  for (size_t j = 0; j < odom.size(); ++j)
    ASSERT_NEAR(odom[j].timestamp_s, 999.9 + 0.02 * static_cast<double>(j), 1e-6) << j;
  ASSERT_EQ(scans.size(), 601u);
  for (size_t k = 0; k < scans.size(); ++k) {
    const OdometryRecord& at_scan = odom[5 + 5 * k];
    ASSERT_NEAR(at_scan.timestamp_s, scans[k].timestamp_s, 1e-6);
    EXPECT_NEAR(at_scan.pose.x, scans[k].odometry.x, 2e-6) << k;
    EXPECT_NEAR(at_scan.pose.y, scans[k].odometry.y, 2e-6) << k;
    EXPECT_NEAR(std::fabs(normalize_angle(at_scan.pose.theta - scans[k].odometry.theta)), 0.0, 2e-6) << k;
  }
}

// Other fields of view: ROBOTLASER1 lines with their own start and increment.
TEST_F(SimulatorTest, WiderLasersWriteRobotLaser1Lines) {
  for (const double fov : {270.0, 360.0}) {
    SimulatorOptions o = short_run();
    o.fov_deg = fov;
    o.beams = 360;
    run(o, "wide" + std::to_string(static_cast<int>(fov)));
    const std::vector<LaserScan> scans = read_scans(path("wide" + std::to_string(static_cast<int>(fov)) + ".log"));
    ASSERT_EQ(scans.size(), 101u);
    const double want_start = fov == 360.0 ? -kPi : -0.75 * kPi;
    const double want_inc = fov == 360.0 ? 2 * kPi / 360 : 1.5 * kPi / 359;
    EXPECT_NEAR(scans[0].start_angle_rad, want_start, 1e-6) << fov;
    EXPECT_NEAR(scans[0].angle_increment_rad, want_inc, 1e-7) << fov;
    EXPECT_EQ(scans[0].ranges_m.size(), 360u);
  }
  SimulatorOptions bad = short_run();
  bad.fov_deg = 400.0;
  EXPECT_THROW(run(bad, "bad"), std::invalid_argument);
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

SimulatorOptions noise_free_odometry(SimulatorOptions o) {
  o.odom_trans_noise = o.odom_rot_per_trans = o.odom_rot_noise = 0.0;
  return o;
}

// Path length at each ground-truth pose (m), from the poses themselves.
std::vector<double> path_lengths(const std::vector<TimedPose>& gt) {
  std::vector<double> path(gt.size(), 0.0);
  for (size_t k = 1; k < gt.size(); ++k)
    path[k] = path[k - 1] + std::hypot(gt[k].pose.x - gt[k - 1].pose.x,
                                       gt[k].pose.y - gt[k - 1].pose.y);
  return path;
}

// Odometry heading minus true heading at every scan (rad, normalised).
std::vector<double> heading_offsets(const std::vector<LaserScan>& scans,
                                    const std::vector<TimedPose>& gt) {
  std::vector<double> off;
  for (size_t k = 0; k < scans.size() && k < gt.size(); ++k)
    off.push_back(normalize_angle(scans[k].odometry.theta - gt[k].pose.theta));
  return off;
}

// The drift options change the odometry only: the truth, the relations and
// every range are the same bytes, and the odometry noise is the same draws
// (per scan, the biased increment is the unbiased one turned by the bias).
TEST_F(SimulatorTest, DriftOptionsChangeOnlyTheOdometry) {
  SimulatorOptions o;
  o.duration_s = 60.0;
  run(o, "plain");
  o.odom_rot_bias_per_m = 0.002;
  run(o, "bias");
  o.odom_scale_error = 0.05;
  o.turn_loss_deg = 20.0;
  run(o, "all");
  const std::vector<LaserScan> plain = read_scans(path("plain.log"));
  const std::vector<TimedPose> gt = read_trajectory(path("plain.gt"));
  for (const char* name : {"bias", "all"}) {
    EXPECT_EQ(slurp(path(std::string(name) + ".gt")), slurp(path("plain.gt"))) << name;
    EXPECT_EQ(slurp(path(std::string(name) + ".rel")), slurp(path("plain.rel"))) << name;
    const std::vector<LaserScan> scans = read_scans(path(std::string(name) + ".log"));
    ASSERT_EQ(scans.size(), plain.size());
    for (size_t k = 0; k < scans.size(); ++k) {
      ASSERT_EQ(scans[k].ranges_m, plain[k].ranges_m) << name << " scan " << k;
      ASSERT_EQ(scans[k].timestamp_s, plain[k].timestamp_s) << name << " scan " << k;
    }
    EXPECT_GT(std::abs(normalize_angle(scans.back().odometry.theta - plain.back().odometry.theta)),
              0.01) << name;
  }
  const std::vector<LaserScan> bias = read_scans(path("bias.log"));
  for (size_t k = 1; k < bias.size(); ++k) {
    const Pose2 db = between(bias[k - 1].odometry, bias[k].odometry);
    const Pose2 dp = between(plain[k - 1].odometry, plain[k].odometry);
    const Pose2 dt = between(gt[k - 1].pose, gt[k].pose);
    const double expected = 0.002 * std::hypot(dt.x, dt.y);  // the scan's bias, < 3e-4 rad
    ASSERT_NEAR(normalize_angle(db.theta - dp.theta), expected, 2e-5) << "scan " << k;
    ASSERT_NEAR(db.x, dp.x, 2e-5) << "scan " << k;
  }
}

// On a noise-free run the heading drift is the bias times the path driven.
TEST_F(SimulatorTest, RotationBiasDriftsTheHeadingByBiasTimesPath) {
  SimulatorOptions o = noise_free_odometry(SimulatorOptions{});
  o.duration_s = 100.0;
  o.odom_rot_bias_per_m = -0.003;
  const SimulationSummary s = run(o);
  const std::vector<LaserScan> scans = read_scans(path("sim.log"));
  const std::vector<TimedPose> gt = read_trajectory(path("sim.gt"));
  const std::vector<double> p = path_lengths(gt), off = heading_offsets(scans, gt);
  ASSERT_EQ(off.size(), gt.size());
  EXPECT_NEAR(p.back(), s.path_length_m, 0.01);
  EXPECT_GT(p.back(), 40.0);
  for (size_t k = 0; k < off.size(); ++k)
    ASSERT_NEAR(off[k], -0.003 * p[k], 1e-4 + 1e-3 * 0.003 * p[k]) << "scan " << k;
}

// The bias that big-loop is for: on one lap, noise-free odometry with
// 0.002 rad/m comes back to the start metres away from it.
TEST_F(SimulatorTest, RotationBiasOpensTheBigLoopsOdometry) {
  SimulatorOptions o = noise_free_odometry(SimulatorOptions{});
  o.world = "big-loop";
  o.duration_s = 480.0;
  o.odom_rot_bias_per_m = 0.002;
  run(o);
  const std::vector<LaserScan> scans = read_scans(path("sim.log"));
  const std::vector<TimedPose> gt = read_trajectory(path("sim.gt"));
  const std::vector<double> p = path_lengths(gt);
  const Point2 start = make_world("big-loop").route().front();
  // The scan at which the truth is back at the start, a lap later.
  size_t back = 0;
  for (size_t k = 0; k < gt.size() && back == 0; ++k)
    if (p[k] > 200.0 && std::hypot(gt[k].pose.x - start.x, gt[k].pose.y - start.y) < 0.3) back = k;
  ASSERT_GT(back, 0u) << "the robot does not come back to the start in 480 s";
  const Pose2 &odo = scans[back].odometry, &tru = gt[back].pose;
  EXPECT_NEAR(normalize_angle(odo.theta - tru.theta), 0.002 * p[back], 1e-3);
  EXPECT_GT(std::hypot(odo.x - tru.x, odo.y - tru.y), 10.0);
}

// On a noise-free run the odometry's distance is (1 + e) times the truth's,
// and its heading stays exact.
TEST_F(SimulatorTest, ScaleErrorScalesTheOdometryDistance) {
  SimulatorOptions o = noise_free_odometry(short_run());
  o.duration_s = 60.0;
  o.odom_scale_error = -0.04;
  run(o);
  const std::vector<LaserScan> scans = read_scans(path("sim.log"));
  const std::vector<TimedPose> gt = read_trajectory(path("sim.gt"));
  ASSERT_EQ(scans.size(), gt.size());
  double odo_path = 0.0;
  for (size_t k = 1; k < scans.size(); ++k) {
    const Pose2 du = between(scans[k - 1].odometry, scans[k].odometry);
    const Pose2 dt = between(gt[k - 1].pose, gt[k].pose);
    odo_path += std::hypot(du.x, du.y);
    ASSERT_NEAR(std::hypot(du.x, du.y), 0.96 * std::hypot(dt.x, dt.y), 1e-5) << "scan " << k;
    ASSERT_NEAR(normalize_angle(du.theta - dt.theta), 0.0, 1e-5) << "scan " << k;
  }
  EXPECT_NEAR(odo_path, 0.96 * path_lengths(gt).back(), 1e-3);
  EXPECT_GT(odo_path, 20.0);
}

// The fast stretches of the truth: [first, last] scan intervals (k, k + 1)
// whose turn rate is >= rate.
std::vector<std::pair<size_t, size_t>> fast_turns(const std::vector<TimedPose>& gt, double rate) {
  std::vector<std::pair<size_t, size_t>> turns;
  bool inside = false;
  for (size_t k = 0; k + 1 < gt.size(); ++k) {
    const double dt = gt[k + 1].timestamp_s - gt[k].timestamp_s;
    const bool fast =
        std::abs(normalize_angle(gt[k + 1].pose.theta - gt[k].pose.theta)) >= rate * dt;
    if (fast && !inside) turns.push_back({k, k});
    if (fast) turns.back().second = k;
    inside = fast;
  }
  return turns;
}

// turn_loss_deg = 20, noise-free: the odometry heading is exact up to the
// first fast turn, 20 degrees off once it is over (turned less than the
// truth), and stays so through every later turn.
TEST_F(SimulatorTest, TurnLossLosesItsDegreesInTheFirstFastTurnOnly) {
  SimulatorOptions o = noise_free_odometry(SimulatorOptions{});
  o.duration_s = 80.0;
  o.turn_loss_deg = 20.0;
  run(o);
  const std::vector<LaserScan> scans = read_scans(path("sim.log"));
  const std::vector<TimedPose> gt = read_trajectory(path("sim.gt"));
  const std::vector<double> off = heading_offsets(scans, gt);
  const auto turns = fast_turns(gt, o.turn_loss_min_rate);
  ASSERT_GE(turns.size(), 3u) << "the office run should turn fast at several corners";
  const size_t first = turns[0].first, after = turns[0].second + 2;
  ASSERT_LT(turns[0].second + 1, turns[1].first);
  for (size_t k = 0; k < first; ++k) ASSERT_NEAR(off[k], 0.0, 1e-5) << "scan " << k;
  // Right after the first fast turn (the office's first is a right turn into
  // the south room: the truth turns clockwise, the odometry 20 degrees less).
  const double turned = normalize_angle(gt[after].pose.theta - gt[first].pose.theta);
  ASSERT_LT(turned, -1.0);
  EXPECT_NEAR(off[after], 20.0 * kPi / 180.0, 1.0 * kPi / 180.0);
  for (size_t k = after; k < off.size(); ++k)
    ASSERT_NEAR(off[k], off[after], 1e-5) << "scan " << k << " (later turns lose nothing)";
}

// If no step turns at turn_loss_min_rate (the robot's limit is 0.6 rad/s),
// nothing is lost; a loss larger than the fast stretch's rotation is capped
// at that rotation (here: part of a 90-degree corner).
TEST_F(SimulatorTest, TurnLossNeedsAFastTurnAndIsCappedByIt) {
  SimulatorOptions o = noise_free_odometry(SimulatorOptions{});
  o.duration_s = 40.0;
  o.turn_loss_deg = 20.0;
  o.turn_loss_min_rate = 0.65;
  run(o, "slow");
  {
    const std::vector<double> off =
        heading_offsets(read_scans(path("slow.log")), read_trajectory(path("slow.gt")));
    for (size_t k = 0; k < off.size(); ++k) ASSERT_NEAR(off[k], 0.0, 1e-5) << "scan " << k;
  }
  o.turn_loss_min_rate = 0.5;
  o.turn_loss_deg = 180.0;
  run(o, "capped");
  const std::vector<TimedPose> gt = read_trajectory(path("capped.gt"));
  const std::vector<double> off = heading_offsets(read_scans(path("capped.log")), gt);
  const double lost = off.back();
  EXPECT_GT(lost, 30.0 * kPi / 180.0);  // the stretch at >= 0.5 rad/s of the first corner
  EXPECT_LT(lost, 0.5 * kPi);           // but not more than the corner's own 90 degrees
}

// big-loop at the defaults: one lap in well under 520 s, back to the start
// and on along the south corridor, never scraping a wall; the first fast turn
// is the ring's first corner.
TEST_F(SimulatorTest, BigLoopDrivesALapAndComesBack) {
  SimulatorOptions o;
  o.world = "big-loop";
  o.duration_s = 520.0;
  const SimulationSummary s = run(o);
  EXPECT_GT(s.path_length_m, 228.8 + 20.0);  // a lap and some
  const std::vector<TimedPose> gt = read_trajectory(path("sim.gt"));
  const World world = make_world(o.world);
  const Point2 start = world.route().front();
  bool away = false, back = false;
  double clearance = 1e9;
  for (const TimedPose& p : gt) {
    const double d = std::hypot(p.pose.x - start.x, p.pose.y - start.y);
    if (d > 30.0) away = true;
    if (away && d < 0.5) back = true;
    for (int i = 0; i < 72; ++i)
      clearance = std::min(clearance, world.cast_ray({p.pose.x, p.pose.y}, i * kPi / 36, 30.0));
  }
  EXPECT_TRUE(back);
  EXPECT_GT(clearance, 0.4);
  const auto turns = fast_turns(gt, o.turn_loss_min_rate);
  ASSERT_GE(turns.size(), 4u);  // the ring's four corners
  EXPECT_NEAR(gt[turns[0].first].pose.x, 81.1, 1.5);
  EXPECT_NEAR(gt[turns[0].first].pose.y, 8.9, 1.5);
  // Relations include loop closures between the start and the second pass.
  size_t loops = 0;
  for (const Relation& r : read_relations(path("sim.rel")))
    if (r.t2_s - r.t1_s > 300.0) ++loops;
  EXPECT_GT(loops, 10u);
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
  const double inf = std::numeric_limits<double>::infinity(), nan = std::nan("");
  for (double bad : {0.11, -0.2, inf, nan})
    o = {}, o.odom_rot_bias_per_m = bad, expect_invalid(o, "odom_rot_bias_per_m", d);
  for (double bad : {0.6, -0.51, -1.0, inf, nan})
    o = {}, o.odom_scale_error = bad, expect_invalid(o, "odom_scale_error", d);
  for (double bad : {-1.0, 181.0, inf, nan})
    o = {}, o.turn_loss_deg = bad, expect_invalid(o, "turn_loss_deg", d);
  for (double bad : {0.0, -0.5, inf, nan})
    o = {}, o.turn_loss_min_rate = bad, expect_invalid(o, "turn_loss_min_rate", d);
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
