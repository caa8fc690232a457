// The built-in simulator (see simulator.h): a unicycle robot follows the
// world's route, a 180-degree laser ray-casts the walls, odometry integrates
// noisy increments of the true motion.
//
// Noise model. The odometry is a random walk: every internal step's true
// increment d = between(true_k, true_k+1) gets zero-mean Gaussian noise whose
// *variance* is proportional to the step (|d_trans| in m, |d_rot| in rad),
//   std(x), std(y) = odom_trans_noise * sqrt(|d_trans|)
//   std(theta)     = sqrt(odom_rot_per_trans^2 * |d_trans| + odom_rot_noise^2 * |d_rot|),
// so the accumulated error does not depend on the 50 Hz integration rate or
// on scan_rate_hz: after driving 1 m (turning 1 rad) the error std is exactly
// the option value, after L metres sqrt(L) times that. At the defaults the
// heading error after the ~139 m of a 300 s office run is ~0.24 rad (1 sigma).
//
// Systematic errors (all off by default; none of them draws random numbers,
// so the noise above is the same with or without them). Before the noise is
// added, the true increment d becomes
//   x, y  -> (1 + odom_scale_error) * (x, y)         (a wrong wheel radius)
//   theta -> k * theta + odom_rot_bias_per_m * |d_trans|
// The bias term is a heading drift of a fixed sign per metre driven (unequal
// wheel diameters): on a noise-free run the odometry heading is off by
// bias * path length, 0.002 rad/m giving 0.46 rad (26 degrees) after a
// 229 m big-loop lap. k is 1 except in the run's first fast turn, the first
// maximal stretch of internal steps with |true turn rate| >= turn_loss_min_rate:
// there k = 1 - L / R, where R is that stretch's true rotation (found by a
// noise-free pre-run of the robot, which is deterministic) and L =
// min(turn_loss_deg in rad, R), so the odometry loses exactly L over the
// stretch, spread in proportion to each step's rotation (wheel slip of a
// skid-steered robot). Later fast turns are reported normally; if no step
// turns that fast, nothing is lost. The robot turns at most 0.6 rad/s
// (robot.cpp); at every 90-degree corner of the built-in worlds it holds that
// rate for about 2 s, so the default 0.5 rad/s takes the first corner (in the
// office, the turn into the south room at ~12 s; in big-loop, the ring's
// first corner at ~132 s).
//
// The faults of SimulatorOptions act on the same increments: every fast
// turn's k is further multiplied by 1 - f (f drawn per turn from the seed's
// stream 3), a slip episode adds +-slip_m / n to the forward (x) component
// of each of its n steps' increments (the episodes drawn from stream 4), so
// the odometry noise (stream 1) and the ranges (stream 2) are the same draws
// with or without them. The whole motion is integrated first; latency then
// reads the odometry at (stamp - latency) between the steps.
//
// In a closed loop a uniform scale error cancels (the odometry's loop is the
// true one, scaled), and the scan matcher corrects heading wherever it sees a
// wall, so neither error by itself leaves a mapped loop open. In big-loop the
// bare stretch of the north corridor is where the matcher cannot see how far
// the robot went: there the filter takes the odometry's distance, elsewhere
// much less of the scale error: odom_scale_error with odom_rot_bias_per_m
// over a lap and more brings the filter alone (no loop closure) back to the
// start metres off, where either option alone leaves the loop nearly closed.
//
// Randomness comes from sim/rng.h (xoshiro256**, Box-Muller), so the files
// are identical for identical options on every run.
#include "sim/simulator.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <tuple>

#include "core/common/laser_scan.h"
#include "core/common/pose.h"
#include "io/log/carmen_writer.h"
#include "io/eval/relations.h"
#include "io/trajectory_io.h"
#include "sim/rng.h"
#include "sim/robot.h"
#include "sim/world.h"

namespace rbpf {
namespace {

using sim_detail::RouteFollower;
using sim_detail::Rng;

constexpr double kStartTime = 1000.0;   // s, timestamp of the first scan
constexpr double kInternalHz = 50.0;    // nominal integration rate
// Relations: local pairs and loop-closure pairs (see make_relations).
constexpr int kRelationStride = 5;      // scans
constexpr double kRelationMinTrans = 1.0;  // m
constexpr double kRelationMinRot = 0.5;    // rad
constexpr int kLoopStride = 10;            // scans
constexpr double kLoopMinPath = 20.0;      // m driven between the two visits
constexpr double kLoopMaxDist = 1.0;       // m between the two poses
constexpr double kLoopMaxRot = 0.5;        // rad

void require(bool ok, const char* option, const std::string& what, double value) {
  if (ok) return;
  std::ostringstream msg;
  msg << "simulator option " << option << " " << what << " (got " << value << ")";
  throw std::invalid_argument(msg.str());
}

void validate(const SimulatorOptions& o) {
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  auto non_negative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  require(positive(o.duration_s), "duration_s", "must be a positive number", o.duration_s);
  require(positive(o.scan_rate_hz), "scan_rate_hz", "must be a positive number", o.scan_rate_hz);
  require(o.duration_s * o.scan_rate_hz <= 1e7, "duration_s * scan_rate_hz",
          "must be at most 1e7 scans", o.duration_s * o.scan_rate_hz);
  require(o.beams >= 2 && o.beams <= 100000, "beams", "must be in [2, 100000]", o.beams);
  require(std::isfinite(o.fov_deg) && o.fov_deg > 0.0 && o.fov_deg <= 360.0, "fov_deg", "must be in (0, 360]",
          o.fov_deg);
  require(positive(o.sensor_range_m), "sensor_range_m", "must be a positive number",
          o.sensor_range_m);
  require(positive(o.no_return_m), "no_return_m", "must be a positive number", o.no_return_m);
  require(non_negative(o.range_noise_m), "range_noise_m", "must be >= 0", o.range_noise_m);
  require(positive(o.speed_mps), "speed_mps", "must be a positive number", o.speed_mps);
  require(non_negative(o.odom_trans_noise), "odom_trans_noise", "must be >= 0",
          o.odom_trans_noise);
  require(non_negative(o.odom_rot_per_trans), "odom_rot_per_trans", "must be >= 0",
          o.odom_rot_per_trans);
  require(non_negative(o.odom_rot_noise), "odom_rot_noise", "must be >= 0", o.odom_rot_noise);
  require(std::isfinite(o.odom_rot_bias_per_m) && std::abs(o.odom_rot_bias_per_m) <= 0.1,
          "odom_rot_bias_per_m", "must be a number in [-0.1, 0.1] (rad per m)",
          o.odom_rot_bias_per_m);
  require(std::isfinite(o.odom_scale_error) && std::abs(o.odom_scale_error) <= 0.5,
          "odom_scale_error", "must be a number in [-0.5, 0.5]", o.odom_scale_error);
  require(non_negative(o.turn_loss_deg) && o.turn_loss_deg <= 180.0, "turn_loss_deg",
          "must be a number in [0, 180] (degrees)", o.turn_loss_deg);
  require(positive(o.turn_loss_min_rate), "turn_loss_min_rate",
          "must be a positive number (rad/s)", o.turn_loss_min_rate);
  require(non_negative(o.odom_rate_hz) && o.odom_rate_hz <= 1000.0, "odom_rate_hz",
          "must be a number in [0, 1000] (Hz, 0: no ODOM lines)", o.odom_rate_hz);
  require(non_negative(o.odom_phase_s) && (o.odom_rate_hz == 0.0 || o.odom_phase_s * o.odom_rate_hz < 1.0),
          "odom_phase_s", "must be in [0, 1 / odom_rate_hz) (s)", o.odom_phase_s);
  require(o.duration_s * o.odom_rate_hz <= 1e8, "duration_s * odom_rate_hz", "must be at most 1e8 ODOM lines",
          o.duration_s * o.odom_rate_hz);
  require(std::isfinite(o.odom_latency_s) && std::abs(o.odom_latency_s) <= 1.0, "odom_latency_s",
          "must be a number in [-1, 1] (s; > 0: the odometry lags the laser)", o.odom_latency_s);
  require(non_negative(o.turn_loss_fraction) && o.turn_loss_fraction <= 0.9, "turn_loss_fraction",
          "must be a number in [0, 0.9]", o.turn_loss_fraction);
  require(non_negative(o.slip_rate_per_min) && o.slip_rate_per_min <= 60.0, "slip_rate_per_min",
          "must be a number in [0, 60] (episodes per minute)", o.slip_rate_per_min);
  require(positive(o.slip_m) && o.slip_m <= 5.0, "slip_m", "must be a number in (0, 5] (m per episode)",
          o.slip_m);
  const std::vector<std::string> modes = odometry_mode_names();
  if (std::find(modes.begin(), modes.end(), o.odometry) == modes.end()) {
    std::string known;
    for (const std::string& m : modes) known += (known.empty() ? "" : ", ") + m;
    throw std::invalid_argument("simulator option odometry: unknown mode '" + o.odometry + "' (known: " + known +
                                ")");
  }
  const Pose2& l = o.laser_offset;
  require(std::isfinite(l.x) && std::abs(l.x) <= 2.0, "laser_offset x", "must be a number in [-2, 2] (m)", l.x);
  require(std::isfinite(l.y) && std::abs(l.y) <= 2.0, "laser_offset y", "must be a number in [-2, 2] (m)", l.y);
  require(std::isfinite(l.theta) && std::abs(l.theta) <= kPi, "laser_offset theta",
          "must be a number in [-pi, pi] (rad)", l.theta);
}

// The ODOM stream of SimulatorOptions::odom_rate_hz: line j at
// first_s + j / rate, emitted as the integration passes its time.
class OdometryStream {
 public:
  OdometryStream(const SimulatorOptions& o, double start_s, std::ostream& log)
      : rate_(o.odom_rate_hz), log_(log) {
    const double lead = std::ceil(0.1 * rate_ - 1e-9) / rate_;  // whole periods, >= 0.1 s
    first_s_ = start_s - lead + o.odom_phase_s;
  }
  bool enabled() const { return rate_ > 0.0; }
  // Lines at or before t_s, the robot at rest at `pose` (before the first scan).
  void at_rest(double t_s, const Pose2& pose) {
    while (enabled() && time(next_) <= t_s) write(time(next_++), pose, {});
    last_s_ = t_s;
  }
  // Lines in (the previous call's t1_s, t1_s], the odometry moving from o0
  // there to o1 at t1_s. Carrying t0 over means no line can fall between two
  // intervals whose ends were computed differently.
  void step(const Pose2& o0, double t1_s, const Pose2& o1) {
    if (!enabled()) return;
    const double t0_s = last_s_, dt = t1_s - t0_s;
    const Pose2 d = between(o0, o1);
    while (time(next_) <= t1_s) {
      const double t = time(next_++);
      write(t, interpolate_pose(o0, o1, (t - t0_s) / dt), {d.x / dt, 0.0, d.theta / dt});
    }
    last_s_ = t1_s;
  }
  // Lines at or before t_s, each the pose and velocity `at(time)` gives: the
  // stream of a run with latency, whose poses are no step's.
  template <class At>
  void until(double t_s, const At& at) {
    while (enabled() && time(next_) <= t_s) {
      const double t = time(next_++);
      const auto [pose, velocity] = at(t);
      write(t, pose, velocity);
    }
  }

 private:
  double time(size_t j) const { return first_s_ + static_cast<double>(j) / rate_; }
  void write(double t, const Pose2& pose, const Pose2& velocity) {
    log_ << format_odom_line({t, pose, velocity.x, velocity.theta}) << '\n';
  }
  double rate_;
  double first_s_ = 0.0;
  double last_s_ = 0.0;  // end of the interval written last
  size_t next_ = 0;
  std::ostream& log_;
};

// Whether a true step turns at least `min_rate` (the test of a fast turn).
bool fast_step(const Pose2& d, double dt, double min_rate) {
  return std::abs(d.theta) >= min_rate * dt;
}

// A fast turn: internal steps [begin, end) (step i moves truth[i] to
// truth[i + 1]) and their total |rotation|.
struct FastTurn {
  size_t begin = 0, end = 0;
  double rotation = 0.0;
};

// The maximal stretches of fast steps among the first `steps` steps of the
// true motion, in order.
std::vector<FastTurn> fast_turns(const std::vector<Pose2>& truth, size_t steps, double dt, double min_rate) {
  std::vector<FastTurn> turns;
  bool inside = false;
  for (size_t i = 0; i < steps; ++i) {
    const Pose2 d = between(truth[i], truth[i + 1]);
    if (fast_step(d, dt, min_rate)) {
      if (!inside) turns.push_back({i, i, 0.0}), inside = true;
      turns.back().rotation += std::abs(d.theta);
      turns.back().end = i + 1;
    } else {
      inside = false;
    }
  }
  return turns;
}

// The per-step rotation factor k of the turn losses (see the top): 1 except
// in fast turns.
std::vector<double> turn_keep_factors(const std::vector<Pose2>& truth, size_t run_steps, double dt,
                                      const SimulatorOptions& o) {
  const size_t steps = truth.size() - 1;
  std::vector<double> keep(steps, 1.0);
  if (o.turn_loss_deg > 0.0) {  // the run's first fast turn
    const std::vector<FastTurn> turns = fast_turns(truth, run_steps, dt, o.turn_loss_min_rate);
    if (!turns.empty()) {
      const FastTurn& t = turns.front();
      const double loss = std::min(o.turn_loss_deg * kPi / 180.0, t.rotation);
      for (size_t i = t.begin; i < t.end; ++i) keep[i] = 1.0 - loss / t.rotation;
    }
  }
  if (o.turn_loss_fraction > 0.0) {  // every fast turn
    Rng rng(o.seed, 3);
    for (const FastTurn& t : fast_turns(truth, steps, dt, o.turn_loss_min_rate)) {
      const double f = o.turn_loss_fraction * rng.uniform();
      for (size_t i = t.begin; i < t.end; ++i) keep[i] *= 1.0 - f;
    }
  }
  return keep;
}

// The extra forward motion (m) each step's odometry reports in slip
// episodes (see the top): 0 outside them.
std::vector<double> slip_extras(size_t steps, double dt, const SimulatorOptions& o) {
  std::vector<double> extra(steps, 0.0);
  if (o.slip_rate_per_min <= 0.0) return extra;
  Rng rng(o.seed, 4);
  const double rate_per_s = o.slip_rate_per_min / 60.0;
  const size_t length = std::max<size_t>(1, static_cast<size_t>(std::lround(kSlipDuration_s / dt)));
  double t = 0.0;  // s after the first scan
  for (;;) {
    t += -std::log(rng.uniform()) / rate_per_s;
    const double sign = rng.uniform() <= 0.5 ? 1.0 : -1.0;
    const double first = std::ceil(t / dt - 1e-9);
    if (!(first < static_cast<double>(steps))) break;
    const size_t begin = static_cast<size_t>(first);
    for (size_t i = begin; i < std::min(steps, begin + length); ++i) extra[i] = sign * o.slip_m / length;
    t = static_cast<double>(begin + length) * dt;  // the next starts after this one ends
  }
  return extra;
}

// The true increment with the systematic errors (see the top), before noise.
// `turn_keep` is k: 1 outside the first fast turn.
Pose2 biased_increment(const Pose2& d, const SimulatorOptions& o, double turn_keep) {
  Pose2 m = d;
  if (o.odom_scale_error != 0.0) {
    m.x *= 1.0 + o.odom_scale_error;
    m.y *= 1.0 + o.odom_scale_error;
  }
  if (turn_keep != 1.0) m.theta *= turn_keep;
  if (o.odom_rot_bias_per_m != 0.0) m.theta += o.odom_rot_bias_per_m * std::hypot(d.x, d.y);
  return m;
}

// The increment `m` (the true one `d` with the systematic errors) with
// odometry noise scaled by the true motion (see the model at the top).
Pose2 noisy_increment(const Pose2& m, const Pose2& d, const SimulatorOptions& o, Rng& rng) {
  const double trans = std::hypot(d.x, d.y), rot = std::abs(d.theta);
  const double sd_t = o.odom_trans_noise * std::sqrt(trans);
  const double var_r = o.odom_rot_per_trans * o.odom_rot_per_trans * trans +
                       o.odom_rot_noise * o.odom_rot_noise * rot;
  const double ex = sd_t * rng.gaussian();
  const double ey = sd_t * rng.gaussian();
  const double et = std::sqrt(var_r) * rng.gaussian();
  return {m.x + ex, m.y + ey, normalize_angle(m.theta + et)};
}

LaserScan make_scan(const World& world, const Pose2& robot, const Pose2& odom, double t,
                    const SimulatorOptions& o, Rng& rng) {
  LaserScan scan;
  scan.timestamp_s = t;
  scan.odometry = odom;
  scan.laser_offset = o.laser_offset;
  const Pose2 truth = compose(robot, o.laser_offset);
  if (o.fov_deg == 180.0) {
    scan.start_angle_rad = -0.5 * kPi;
    // The CARMEN FLASER convention (see carmen_parser.h).
    scan.angle_increment_rad = o.beams % 2 == 0 ? kPi / o.beams : kPi / (o.beams - 1);
  } else if (o.fov_deg == 360.0) {
    scan.start_angle_rad = -kPi;
    scan.angle_increment_rad = 2.0 * kPi / o.beams;
  } else {
    const double fov = o.fov_deg * kPi / 180.0;
    scan.start_angle_rad = -0.5 * fov;
    scan.angle_increment_rad = fov / (o.beams - 1);
  }
  scan.ranges_m.resize(static_cast<size_t>(o.beams));
  for (int i = 0; i < o.beams; ++i) {
    const double a = truth.theta + scan.start_angle_rad + i * scan.angle_increment_rad;
    const double d = world.cast_ray({truth.x, truth.y}, a, o.sensor_range_m);
    const double noise = o.range_noise_m * rng.gaussian();
    const double r = std::isinf(d) ? o.no_return_m : std::max(0.0, d + noise);
    scan.ranges_m[static_cast<size_t>(i)] = static_cast<float>(r);
  }
  return scan;
}

// Local pairs: from every kRelationStride-th scan to the first later scan
// at least kRelationMinTrans away or kRelationMinRot turned. Loop pairs: from
// every kLoopStride-th scan to the closest scan reached after driving at
// least kLoopMinPath further, if that one is close in position and heading.
std::vector<Relation> make_relations(const std::vector<TimedPose>& gt,
                                     const std::vector<double>& path) {
  std::vector<Relation> rels;
  auto add = [&](size_t i, size_t j) {
    rels.push_back({gt[i].timestamp_s, gt[j].timestamp_s, between(gt[i].pose, gt[j].pose)});
  };
  for (size_t i = 0; i < gt.size(); i += kRelationStride) {
    for (size_t j = i + 1; j < gt.size(); ++j) {
      const Pose2 d = between(gt[i].pose, gt[j].pose);
      if (std::hypot(d.x, d.y) >= kRelationMinTrans || std::abs(d.theta) >= kRelationMinRot) {
        add(i, j);
        break;
      }
    }
  }
  for (size_t i = 0; i < gt.size(); i += kLoopStride) {
    size_t best = 0;
    double best_dist = std::numeric_limits<double>::infinity();
    for (size_t j = i + 1; j < gt.size(); ++j) {
      if (path[j] - path[i] < kLoopMinPath) continue;
      const Pose2 d = between(gt[i].pose, gt[j].pose);
      const double dist = std::hypot(d.x, d.y);
      if (dist < best_dist && std::abs(d.theta) <= kLoopMaxRot) {
        best_dist = dist;
        best = j;
      }
    }
    if (best_dist <= kLoopMaxDist) add(i, best);
  }
  std::sort(rels.begin(), rels.end(), [](const Relation& a, const Relation& b) {
    return std::tie(a.t1_s, a.t2_s) < std::tie(b.t1_s, b.t2_s);
  });
  return rels;
}

}  // namespace

std::vector<std::string> odometry_mode_names() { return {"wheel", "none"}; }

SimulationSummary simulate(const SimulatorOptions& options, const std::string& log_path,
                           const std::string& ground_truth_path,
                           const std::string& relations_path) {
  validate(options);
  const World world = make_world(options.world);

  std::ofstream log(log_path);
  if (!log) throw std::runtime_error("simulate: cannot write log '" + log_path + "'");
  log << "# rbpf-slam simulator: world " << world.name() << ", seed " << options.seed
      << ", " << options.beams << " beams, " << options.scan_rate_hz << " Hz\n";

  // Scans at t = k / rate for k = 0 .. floor(duration * rate), integrated in
  // an integer number of internal steps per scan interval (about 50 Hz).
  const size_t scans = static_cast<size_t>(std::floor(options.duration_s * options.scan_rate_hz +
                                                      1e-9)) + 1;
  const int steps = std::max(1, static_cast<int>(std::lround(kInternalHz / options.scan_rate_hz)));
  const double dt = 1.0 / (options.scan_rate_hz * steps);
  const size_t run_steps = (scans - 1) * static_cast<size_t>(steps);

  // The motion at every internal step i (time kStartTime + i * dt): the
  // truth, and the odometry integrated from it. It goes on after the last
  // scan for the ODOM lines of its interval and for a latency's late poses.
  const double lead_s = std::max(0.0, -options.odom_latency_s);
  const size_t total_steps = run_steps + static_cast<size_t>(steps) +
                             static_cast<size_t>(std::ceil(lead_s / dt)) + 1;
  std::vector<Pose2> truth, odom;
  truth.reserve(total_steps + 1);
  odom.reserve(total_steps + 1);
  {
    RouteFollower robot(world.route(), options.speed_mps);
    truth.push_back(robot.pose());
    for (size_t i = 0; i < total_steps; ++i) {
      robot.step(dt);
      truth.push_back(robot.pose());
    }
  }
  const bool wheel = options.odometry == "wheel";
  odom.push_back(truth.front());
  if (wheel) {
    const std::vector<double> keep = turn_keep_factors(truth, run_steps, dt, options);
    const std::vector<double> slip = slip_extras(total_steps, dt, options);
    Rng odom_rng(options.seed, 1);
    for (size_t i = 0; i < total_steps; ++i) {
      const Pose2 d = between(truth[i], truth[i + 1]);
      Pose2 m = biased_increment(d, options, keep[i]);
      if (slip[i] != 0.0) m.x += slip[i];
      odom.push_back(compose(odom.back(), noisy_increment(m, d, options, odom_rng)));
    }
  } else {
    const Pose2 first = odom.front();
    odom.resize(total_steps + 1, first);
  }
  // The odometry written at time t: that of t - latency, at rest before the
  // start, between steps interpolated; and its velocity.
  const double latency_s = wheel ? options.odom_latency_s : 0.0;
  const auto odometry_at = [&](double t) -> std::pair<Pose2, Pose2> {
    const double u = (t - latency_s - kStartTime) / dt;
    if (!(u > 0.0)) return {odom.front(), Pose2{}};
    const size_t i = std::min(static_cast<size_t>(u), total_steps - 1);
    const Pose2 d = between(odom[i], odom[i + 1]);
    return {interpolate_pose(odom[i], odom[i + 1], u - static_cast<double>(i)),
            Pose2{d.x / dt, 0.0, d.theta / dt}};
  };

  Rng laser_rng(options.seed, 2);
  double path_length = 0.0;
  std::vector<TimedPose> gt;
  std::vector<double> path;  // path length at each scan, m
  gt.reserve(scans);
  path.reserve(scans);
  OdometryStream odometry_stream(options, kStartTime, log);
  if (latency_s == 0.0) odometry_stream.at_rest(kStartTime, odom.front());
  // The ODOM lines of the scan interval from scan k at t_from (with a
  // latency, those before each scan are written as it comes).
  const auto stream_interval = [&](size_t k, double t_from) {
    if (!odometry_stream.enabled()) return;
    if (latency_s != 0.0) {
      if (k + 1 == scans) odometry_stream.until(t_from + steps * dt, odometry_at);
      return;
    }
    for (int s = 0; s < steps; ++s) {
      const size_t i = k * static_cast<size_t>(steps) + static_cast<size_t>(s);
      odometry_stream.step(odom[i], t_from + (s + 1) * dt, odom[i + 1]);
    }
  };
  for (size_t k = 0; k < scans; ++k) {
    const double t = kStartTime + static_cast<double>(k) / options.scan_rate_hz;
    const size_t i = k * static_cast<size_t>(steps);
    if (latency_s != 0.0) odometry_stream.until(t, odometry_at);
    gt.push_back({t, truth[i]});
    path.push_back(path_length);
    const Pose2 scan_odom = latency_s == 0.0 ? odom[i] : odometry_at(t).first;
    const LaserScan scan = make_scan(world, truth[i], scan_odom, t, options, laser_rng);
    log << (options.fov_deg == 180.0 ? format_flaser_line(scan) : format_robotlaser1_line(scan, options.no_return_m))
        << '\n';
    stream_interval(k, t);  // after the last scan too
    if (k + 1 == scans) break;
    for (size_t s = i; s < i + static_cast<size_t>(steps); ++s) {
      const Pose2 d = between(truth[s], truth[s + 1]);
      path_length += std::hypot(d.x, d.y);
    }
  }
  log.close();
  if (!log) throw std::runtime_error("simulate: failed writing log '" + log_path + "'");

  const std::vector<Relation> rels = make_relations(gt, path);
  write_trajectory(ground_truth_path, gt);
  write_relations(relations_path, rels);

  SimulationSummary summary;
  summary.scans = scans;
  summary.relations = rels.size();
  summary.duration_s = static_cast<double>(scans - 1) / options.scan_rate_hz;
  summary.path_length_m = path_length;
  return summary;
}

}  // namespace rbpf
