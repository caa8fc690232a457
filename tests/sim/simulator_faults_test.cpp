// The simulator's odometry faults (latency, turn loss on every fast turn,
// slip episodes, no odometry), the laser's mounting offset and the
// corridor-rooms world: each changes the log as SimulatorOptions documents,
// never the ground truth.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/common/laser_scan.h"
#include "core/common/pose.h"
#include "io/log/carmen_parser.h"
#include "io/trajectory_io.h"
#include "sim/robot.h"
#include "sim/simulator.h"
#include "sim/world.h"

namespace rbpf {
namespace {

namespace fs = std::filesystem;

class FaultsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("rbpf_faults_" + std::string(info->name()) + "_" +
            std::to_string(std::chrono::steady_clock::now().time_since_epoch().count()));
    fs::create_directories(dir_);
  }
  void TearDown() override {
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  void run(const SimulatorOptions& o, const std::string& prefix = "sim") {
    simulate(o, path(prefix + ".log"), path(prefix + ".gt"), path(prefix + ".rel"));
  }
  fs::path dir_;
};

std::string slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Log {
  std::vector<LaserScan> scans;
  std::vector<OdometryRecord> odom;
};

Log read_log(const std::string& path) {
  std::ifstream in(path);
  Log log;
  std::string line;
  while (std::getline(in, line)) {
    LaserScan scan;
    OdometryRecord odom;
    const CarmenLine r = parse_carmen_line(line, scan, odom);
    EXPECT_NE(r.kind, CarmenLineKind::Malformed) << r.error;
    if (r.kind == CarmenLineKind::Laser) log.scans.push_back(scan);
    if (r.kind == CarmenLineKind::Odometry) log.odom.push_back(odom);
  }
  return log;
}

SimulatorOptions noise_free(double duration_s) {
  SimulatorOptions o;
  o.duration_s = duration_s;
  o.odom_trans_noise = o.odom_rot_per_trans = o.odom_rot_noise = 0.0;
  return o;
}

double position_error(const Pose2& a, const Pose2& b) { return std::hypot(a.x - b.x, a.y - b.y); }

// Noise-free odometry is the truth; with latency S the scan at t carries the
// truth of t - S. S = +-0.2 s is one scan interval: scan k carries the truth
// of scan k -+ 1 (at rest before the first). S = 0.1 s falls between two
// scans: the truth interpolated there, to the robot's acceleration's error.
TEST_F(FaultsTest, LatencyShiftsTheWrittenOdometryAgainstTheTruth) {
  SimulatorOptions o = noise_free(40.0);
  run(o, "plain");
  const std::vector<TimedPose> gt = read_trajectory(path("plain.gt"));
  for (double latency : {0.2, -0.2, 0.1}) {
    o.odom_latency_s = latency;
    run(o, "late");
    EXPECT_EQ(slurp(path("late.gt")), slurp(path("plain.gt"))) << latency;
    const std::vector<LaserScan> scans = read_log(path("late.log")).scans;
    ASSERT_EQ(scans.size(), gt.size());
    double largest_shift = 0.0;
    for (size_t k = 0; k + 1 < scans.size(); ++k) {
      Pose2 expected;
      if (latency == 0.2) expected = gt[k == 0 ? 0 : k - 1].pose;
      if (latency == -0.2) expected = gt[k + 1].pose;
      if (latency == 0.1) expected = k == 0 ? gt[0].pose : interpolate_pose(gt[k - 1].pose, gt[k].pose, 0.5);
      // Halfway between scans, the truth is off their mean by at most
      // a T^2 / 8 (T = 0.2 s): 2.5 mm at 0.5 m/s^2, 0.01 rad at 2 rad/s^2.
      const bool between_scans = latency == 0.1;
      ASSERT_LT(position_error(scans[k].odometry, expected), between_scans ? 3e-3 : 2e-6)
          << latency << " scan " << k;
      ASSERT_NEAR(normalize_angle(scans[k].odometry.theta - expected.theta), 0.0, between_scans ? 0.011 : 2e-6)
          << latency << " scan " << k;
      largest_shift = std::max(largest_shift, position_error(scans[k].odometry, gt[k].pose));
    }
    EXPECT_GT(largest_shift, 0.04) << latency;  // the robot drives ~0.1 m per scan
  }
}

// The ODOM stream is shifted with the scans: at each scan's time stamp its
// line (the stream at 50 Hz hits every scan time) is the scan's odometry.
TEST_F(FaultsTest, LatencyShiftsTheOdometryStreamWithTheScans) {
  SimulatorOptions o = noise_free(20.0);
  o.odom_latency_s = -0.13;
  o.odom_rate_hz = 50.0;
  o.odom_phase_s = 0.0;
  run(o);
  const Log log = read_log(path("sim.log"));
  size_t matched = 0;
  for (const LaserScan& scan : log.scans)
    for (const OdometryRecord& r : log.odom)
      if (std::abs(r.timestamp_s - scan.timestamp_s) < 1e-6) {
        ASSERT_LT(position_error(r.pose, scan.odometry), 2e-6) << scan.timestamp_s;
        ++matched;
      }
  EXPECT_EQ(matched, log.scans.size());
}

// The true motion at the integration steps (50 Hz at 5 scans/s: 10 per
// scan), for the turn tests.
std::vector<Pose2> true_steps(const SimulatorOptions& o, size_t steps) {
  sim_detail::RouteFollower robot(make_world(o.world).route(), o.speed_mps);
  std::vector<Pose2> poses{robot.pose()};
  for (size_t i = 0; i < steps; ++i) robot.step(0.02), poses.push_back(robot.pose());
  return poses;
}

// Every fast turn (a stretch of steps at >= turn_loss_min_rate) loses a
// fraction in (0, F] of its rotation, a different one per turn; the heading
// is exact elsewhere. Read from the odometry's heading error before and
// after each stretch, on noise-free odometry.
TEST_F(FaultsTest, EveryFastTurnLosesItsDrawnFraction) {
  SimulatorOptions o = noise_free(80.0);
  o.turn_loss_fraction = 0.3;
  run(o);
  const std::vector<LaserScan> scans = read_log(path("sim.log")).scans;
  const std::vector<TimedPose> gt = read_trajectory(path("sim.gt"));
  const std::vector<Pose2> truth = true_steps(o, (gt.size() - 1) * 10);
  std::vector<double> off;
  for (size_t k = 0; k < gt.size(); ++k) off.push_back(normalize_angle(scans[k].odometry.theta - gt[k].pose.theta));
  struct Stretch {
    size_t begin, end;
    double rotation;
  };
  std::vector<Stretch> turns;
  bool inside = false;
  for (size_t i = 0; i + 1 < truth.size(); ++i) {
    const double d = normalize_angle(truth[i + 1].theta - truth[i].theta);
    if (std::abs(d) >= o.turn_loss_min_rate * 0.02) {
      if (!inside) turns.push_back({i, i, 0.0}), inside = true;
      turns.back().end = i + 1, turns.back().rotation += d;
    } else {
      inside = false;
    }
  }
  ASSERT_GE(turns.size(), 4u);
  double lo = 1.0, hi = 0.0, previous_after = 0.0;
  size_t previous_scan = 0;
  for (const Stretch& t : turns) {
    const size_t before = t.begin / 10, after = (t.end + 9) / 10;
    if (after >= off.size()) break;
    // Nothing lost between two fast turns.
    for (size_t k = previous_scan; k <= before; ++k) ASSERT_NEAR(off[k], previous_after, 1e-5) << "scan " << k;
    const double lost = -(off[after] - off[before]);  // odometry turned less than the truth
    const double fraction = lost / t.rotation;
    EXPECT_GT(fraction, 0.0) << "turn at step " << t.begin;
    EXPECT_LE(fraction, 0.3 + 1e-4) << "turn at step " << t.begin;
    lo = std::min(lo, fraction), hi = std::max(hi, fraction);
    previous_after = off[after], previous_scan = after;
  }
  EXPECT_GT(hi - lo, 0.01) << "each turn draws its own fraction";
  // Slow turns lose nothing: with no step that fast, the heading stays exact.
  o.turn_loss_min_rate = 0.65;
  run(o, "slow");
  const std::vector<LaserScan> slow = read_log(path("slow.log")).scans;
  for (size_t k = 0; k < slow.size(); ++k)
    ASSERT_NEAR(normalize_angle(slow[k].odometry.theta - gt[k].pose.theta), 0.0, 1e-5) << "scan " << k;
}

// Slip episodes: noise-free odometry leaves the truth (its heading stays
// exact) only in episodes of 0.5 s, each adding or missing slip_m of forward
// motion (along the heading of the moment: the whole of slip_m where the
// robot drives straight); their number is about what the rate gives (gaps of
// mean 60 / rate s after each episode).
TEST_F(FaultsTest, SlipsAppearAtTheirRateAndSize) {
  SimulatorOptions o = noise_free(300.0);
  o.slip_rate_per_min = 10.0;
  o.slip_m = 0.3;
  run(o);
  const std::vector<LaserScan> scans = read_log(path("sim.log")).scans;
  const std::vector<TimedPose> gt = read_trajectory(path("sim.gt"));
  struct Episode {
    double forward_m;  // along the heading at its start
    double turned;     // rad, over it
  };
  std::vector<Episode> episodes;
  size_t first = 0, length = 0;  // the run of scans over which the error changes
  size_t slipping = 0;            // scan intervals with some slip
  const auto error = [&](size_t k) {
    return Point2{scans[k].odometry.x - gt[k].pose.x, scans[k].odometry.y - gt[k].pose.y};
  };
  for (size_t k = 1; k < scans.size(); ++k) {
    ASSERT_NEAR(normalize_angle(scans[k].odometry.theta - gt[k].pose.theta), 0.0, 1e-5) << "scan " << k;
    const Point2 e0 = error(k - 1), e1 = error(k);
    if (std::hypot(e1.x - e0.x, e1.y - e0.y) > 1e-5) {
      if (length++ == 0) first = k - 1;
      ++slipping;
    } else if (length > 0) {
      const Point2 a = error(first), b = error(k - 1);
      const double h = gt[first].pose.theta;
      episodes.push_back({(b.x - a.x) * std::cos(h) + (b.y - a.y) * std::sin(h),
                          std::abs(normalize_angle(gt[k - 1].pose.theta - h))});
      length = 0;
    }
  }
  size_t count = 0, forward = 0, backward = 0;
  for (const Episode& e : episodes) {
    // Back-to-back episodes merge: n of one sign (n slip_m), or two of
    // opposite signs (nothing in all, counted as two).
    const double n = std::round(std::abs(e.forward_m) / o.slip_m);
    EXPECT_LE(std::abs(e.forward_m), std::max(n, 1.0) * o.slip_m + 1e-4);
    if (e.turned < 0.02) {
      EXPECT_NEAR(std::abs(e.forward_m), n * o.slip_m, 2e-3) << "a straight episode";
    }
    count += n == 0.0 ? 2 : static_cast<size_t>(n);
    (e.forward_m > 0 ? forward : backward) += 1;
  }
  // 300 s at one episode per 6.5 s: ~46, a Poisson spread of ~7.
  EXPECT_GE(count, 28u);
  EXPECT_LE(count, 66u);
  EXPECT_GT(forward, 5u);
  EXPECT_GT(backward, 5u);
  EXPECT_LE(slipping, 4 * count) << "an episode spans at most 4 scan intervals (0.5 s)";
}

// --odom none: every odometry pose written, in the scans and the ODOM
// lines, is the first pose; the truth and the ranges are those of a run with
// wheel odometry.
TEST_F(FaultsTest, NoOdometryWritesTheFirstPoseThroughout) {
  SimulatorOptions o;
  o.duration_s = 30.0;
  o.odom_rate_hz = 20.0;
  run(o, "wheel");
  o.odometry = "none";
  o.odom_latency_s = 0.3;  // nothing to shift
  run(o, "none");
  EXPECT_EQ(slurp(path("none.gt")), slurp(path("wheel.gt")));
  const Log wheel = read_log(path("wheel.log")), none = read_log(path("none.log"));
  const std::vector<TimedPose> gt = read_trajectory(path("none.gt"));
  ASSERT_EQ(none.scans.size(), wheel.scans.size());
  for (size_t k = 0; k < none.scans.size(); ++k) {
    ASSERT_EQ(none.scans[k].ranges_m, wheel.scans[k].ranges_m) << "scan " << k;
    ASSERT_LT(position_error(none.scans[k].odometry, gt[0].pose), 1e-6) << "scan " << k;
    ASSERT_NEAR(none.scans[k].odometry.theta, gt[0].pose.theta, 1e-6) << "scan " << k;
  }
  ASSERT_FALSE(none.odom.empty());
  for (const OdometryRecord& r : none.odom) {
    ASSERT_LT(position_error(r.pose, gt[0].pose), 1e-6) << r.timestamp_s;
    ASSERT_EQ(r.tv_mps, 0.0);
  }
  EXPECT_GT(position_error(wheel.scans.back().odometry, gt[0].pose), 5.0);
}

// The laser's mounting offset: written into each laser pose (read back as
// the scan's laser offset), rays cast from the laser's true pose; the ground
// truth is the robot's.
TEST_F(FaultsTest, LaserOffsetIsWrittenAndCastFrom) {
  SimulatorOptions o = noise_free(10.0);
  o.range_noise_m = 0.0;
  run(o, "plain");
  o.laser_offset = {0.3, -0.1, 0.05};
  run(o, "offset");
  EXPECT_EQ(slurp(path("offset.gt")), slurp(path("plain.gt")));
  const std::vector<LaserScan> scans = read_log(path("offset.log")).scans;
  const std::vector<TimedPose> gt = read_trajectory(path("offset.gt"));
  const World world = make_world(o.world);
  for (size_t k = 0; k < scans.size(); k += 7) {
    const LaserScan& s = scans[k];
    EXPECT_NEAR(s.laser_offset.x, 0.3, 2e-6);
    EXPECT_NEAR(s.laser_offset.y, -0.1, 2e-6);
    EXPECT_NEAR(s.laser_offset.theta, 0.05, 2e-6);
    const Pose2 laser = compose(gt[k].pose, o.laser_offset);
    for (size_t i = 0; i < s.ranges_m.size(); i += 17) {
      const double a = laser.theta + s.start_angle_rad + static_cast<double>(i) * s.angle_increment_rad;
      const double d = world.cast_ray({laser.x, laser.y}, a, o.sensor_range_m);
      ASSERT_NEAR(s.ranges_m[i], std::isinf(d) ? o.no_return_m : d, 0.006) << "scan " << k << " beam " << i;
    }
  }
}

// corridor-rooms: a lap drives the corridor into ten rooms (five off each
// side) and back, returns to the start, and keeps clear of every wall.
TEST_F(FaultsTest, CorridorRoomsLapVisitsEveryRoomAndComesBack) {
  SimulatorOptions o;
  o.world = "corridor-rooms";
  o.duration_s = 520.0;  // back at the start after ~514 s
  run(o);
  const std::vector<TimedPose> gt = read_trajectory(path("sim.gt"));
  const World world = make_world(o.world);
  const Point2 start = world.route().front();
  int north = 0, south = 0, side = 0;  // side: where the robot is now (+1 a north room)
  bool away = false, back = false;
  double clearance = 1e9, east = 0.0;
  for (const TimedPose& p : gt) {
    const int now = p.pose.y > 12.4 + 1.0 ? 1 : p.pose.y < 10.0 - 1.0 ? -1 : 0;
    if (now != side && now == 1) ++north;
    if (now != side && now == -1) ++south;
    side = now;
    east = std::max(east, p.pose.x);
    const double d = std::hypot(p.pose.x - start.x, p.pose.y - start.y);
    if (d > 30.0) away = true;
    if (away && d < 0.5) back = true;
    for (int i = 0; i < 72; ++i)
      clearance = std::min(clearance, world.cast_ray({p.pose.x, p.pose.y}, i * kPi / 36, 30.0));
  }
  EXPECT_EQ(north, 5);
  EXPECT_EQ(south, 5);
  EXPECT_GT(east, 60.0);
  EXPECT_TRUE(back);
  EXPECT_GT(clearance, 0.4);
}

// The odometry increment of each scan interval, (k - 1, k), from scan k - 1's frame.
std::vector<Pose2> increments(const std::vector<LaserScan>& scans) {
  std::vector<Pose2> d;
  for (size_t k = 1; k < scans.size(); ++k) d.push_back(between(scans[k - 1].odometry, scans[k].odometry));
  return d;
}

bool same_pose(const Pose2& a, const Pose2& b, double tol) {
  return position_error(a, b) <= tol && std::abs(normalize_angle(a.theta - b.theta)) <= tol;
}

// With the odometry noise on: each fault changes the odometry only where it
// acts, from the same noise draws (its own random numbers come from streams
// of their own), and never the truth, the relations, the time stamps or the
// ranges (but for the laser offset, which moves the laser, not the odometry).
TEST_F(FaultsTest, FaultsActOnlyWhereTheyActAndKeepTheNoiseDraws) {
  SimulatorOptions o;
  o.duration_s = 80.0;
  run(o, "plain");
  const std::vector<LaserScan> plain = read_log(path("plain.log")).scans;
  const std::vector<TimedPose> gt = read_trajectory(path("plain.gt"));
  const std::vector<Pose2> plain_d = increments(plain);
  ASSERT_EQ(plain.size(), gt.size());
  struct Case {
    const char* name;
    void (*set)(SimulatorOptions&);
  };
  const Case cases[] = {
      {"latency", [](SimulatorOptions& f) { f.odom_latency_s = 0.2; }},
      {"turn-loss", [](SimulatorOptions& f) { f.turn_loss_fraction = 0.3; }},
      {"slips", [](SimulatorOptions& f) { f.slip_rate_per_min = 6.0, f.slip_m = 0.2; }},
      {"laser-offset", [](SimulatorOptions& f) { f.laser_offset = {0.2, 0.05, 0.03}; }},
  };
  for (const Case& c : cases) {
    SimulatorOptions f = o;
    c.set(f);
    run(f, c.name);
    EXPECT_EQ(slurp(path(std::string(c.name) + ".gt")), slurp(path("plain.gt"))) << c.name;
    EXPECT_EQ(slurp(path(std::string(c.name) + ".rel")), slurp(path("plain.rel"))) << c.name;
    const std::vector<LaserScan> scans = read_log(path(std::string(c.name) + ".log")).scans;
    ASSERT_EQ(scans.size(), plain.size()) << c.name;
    for (size_t k = 0; k < scans.size(); ++k) {
      ASSERT_EQ(scans[k].timestamp_s, plain[k].timestamp_s) << c.name << " scan " << k;
      if (f.laser_offset.x == 0.0) {
        ASSERT_EQ(scans[k].ranges_m, plain[k].ranges_m) << c.name << " scan " << k;
      }
    }
    const std::vector<Pose2> d = increments(scans);
    const std::string name = c.name;
    size_t changed = 0;  // intervals whose increment is not the plain run's
    for (size_t k = 0; k < d.size(); ++k) {
      const bool same = same_pose(d[k], plain_d[k], 2e-5);
      changed += same ? 0 : 1;
      const double true_turn = std::abs(normalize_angle(gt[k + 1].pose.theta - gt[k].pose.theta));
      if (name == "latency") {
        // One scan interval late: scan k + 1 carries scan k's odometry, noise and all.
        ASSERT_TRUE(same_pose(scans[k + 1].odometry, plain[k].odometry, 2e-6)) << "scan " << k + 1;
      } else if (name == "turn-loss") {
        // An interval with no fast step (each turns >= 0.01 rad) keeps its increment.
        if (!same) {
          ASSERT_GE(true_turn, f.turn_loss_min_rate * 0.02 - 1e-6) << "interval " << k;
        }
      } else if (name == "slips") {
        // Slips move forward only: every heading is the plain run's.
        ASSERT_NEAR(normalize_angle(scans[k + 1].odometry.theta - plain[k + 1].odometry.theta), 0.0, 2e-6)
            << "scan " << k + 1;
      } else {  // the laser offset: the odometry is the plain run's
        ASSERT_TRUE(same_pose(scans[k + 1].odometry, plain[k + 1].odometry, 2e-6)) << "scan " << k + 1;
      }
    }
    if (name == "turn-loss" || name == "slips") {
      EXPECT_GT(changed, 3u) << name;
      EXPECT_LT(changed, d.size() / 2) << name << ": the fault acts in places only";
    }
  }
}

// The faults' own random numbers are the seed's: the same options give the
// same bytes, another seed other turn losses and other slips.
TEST_F(FaultsTest, FaultedRunsAreReproducibleAndFollowTheSeed) {
  SimulatorOptions o = noise_free(60.0);
  o.turn_loss_fraction = 0.3;
  o.slip_rate_per_min = 6.0;
  o.odom_latency_s = -0.1;
  o.odom_rot_bias_per_m = 0.002;
  o.seed = 5;
  run(o, "a");
  run(o, "b");
  EXPECT_EQ(slurp(path("a.log")), slurp(path("b.log")));
  o.seed = 6;
  run(o, "c");
  EXPECT_EQ(slurp(path("a.gt")), slurp(path("c.gt")));
  const std::vector<LaserScan> a = read_log(path("a.log")).scans, c = read_log(path("c.log")).scans;
  ASSERT_EQ(a.size(), c.size());
  // Noise-free: the two runs differ only by their faults' draws, in heading
  // (the turns) and in position (the slips).
  double heading = 0.0, position = 0.0;
  for (size_t k = 0; k < a.size(); ++k) {
    heading = std::max(heading, std::abs(normalize_angle(a[k].odometry.theta - c[k].odometry.theta)));
    position = std::max(position, position_error(a[k].odometry, c[k].odometry));
  }
  EXPECT_GT(heading, 0.005);
  EXPECT_GT(position, 0.05);
}

void expect_invalid(SimulatorOptions o, const std::string& must_mention, const std::string& dir) {
  try {
    simulate(o, dir + "/x.log", dir + "/x.gt", dir + "/x.rel");
    ADD_FAILURE() << "expected std::invalid_argument mentioning " << must_mention;
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(must_mention), std::string::npos) << e.what();
  }
}

TEST_F(FaultsTest, InvalidFaultOptionsThrowNamingTheOption) {
  const std::string d = dir_.string();
  const double inf = std::numeric_limits<double>::infinity(), nan = std::nan("");
  SimulatorOptions o;
  for (double bad : {1.01, -1.5, inf, nan}) o = {}, o.odom_latency_s = bad, expect_invalid(o, "odom_latency_s", d);
  for (double bad : {-0.1, 0.91, nan}) o = {}, o.turn_loss_fraction = bad, expect_invalid(o, "turn_loss_fraction", d);
  for (double bad : {-1.0, 61.0, nan}) o = {}, o.slip_rate_per_min = bad, expect_invalid(o, "slip_rate_per_min", d);
  for (double bad : {0.0, -0.2, 5.5, nan}) o = {}, o.slip_m = bad, expect_invalid(o, "slip_m", d);
  o = {}, o.odometry = "wheels", expect_invalid(o, "wheel, none", d);
  o = {}, o.laser_offset.x = 2.5, expect_invalid(o, "laser_offset x", d);
  o = {}, o.laser_offset.y = nan, expect_invalid(o, "laser_offset y", d);
  o = {}, o.laser_offset.theta = 4.0, expect_invalid(o, "laser_offset theta", d);
  EXPECT_FALSE(fs::exists(dir_ / "x.log"));
}

}  // namespace
}  // namespace rbpf
