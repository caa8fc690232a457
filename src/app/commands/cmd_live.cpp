// rbpf-slam live --out DIR: map online from LCM laser (bot_core.planar_lidar_t)
// and odometry (bot_core.pose_t) paired by time (lcm/live_input.h), publishing
// as `map --publish` does and, with every odometry message, the corrected
// robot pose (lcm/robot_pose_publisher.h). Runs
// until SIGINT/SIGTERM, or --idle-exit seconds without a scan (counted from
// the start until the first one), then writes the same files as `map`; with
// --save-every, also every that many seconds while it runs.
#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <memory>
#include <stdexcept>

#include "app/commands/commands.h"
#include "app/mapping_session.h"
#include "app/options/slam_options.h"
#include "core/common/laser_scan.h"
#include "core/common/stopwatch.h"
#include "core/odometry/corrected_odometry.h"
#include "lcm/live_input.h"
#include "lcm/robot_pose_publisher.h"

namespace rbpf {
namespace {

std::atomic<bool> g_stop{false};  // set by the signal handler only
extern "C" void on_signal(int) { g_stop = true; }

struct LiveArgs {
  std::string out_dir;
  SlamOptions slam;
  PublishOptions publish_options;
  LiveInputOptions input;
  std::vector<double> laser_offset;
  std::string pairing = "interpolate";
  double idle_exit_s = 0.0;
  double save_every_s = 0.0;
  bool no_publish = false;
};

int64_t scans_without_odometry(const LiveInputStats& s) {
  return s.without_odometry + s.older_than_odometry + s.in_odometry_gap + s.odometry_timeout;
}

// What the input counted, for summary.json's "scans" (and "odometry").
nlohmann::json source_summary(const LiveInputStats& s, const LiveInputOptions& o,
                              const RobotPosePublisher* robot_pose) {
  nlohmann::json fit = {{"applied_s", o.laser_time_offset_s}, {"pairs", s.time_offset.pairs},
                        {"fitted_s", nullptr}};
  if (s.time_offset.valid) fit["fitted_s"] = o.laser_time_offset_s + s.time_offset.offset_s;
  return {{"read", s.laser_messages},
          {"dropped_busy", s.dropped},
          {"without_odometry", s.without_odometry},
          {"older_than_odometry", s.older_than_odometry},
          {"in_odometry_gap", s.in_odometry_gap},
          {"odometry_timeout", s.odometry_timeout},
          {"laser_backwards", s.laser_backwards},
          {"laser_clock_jumps", s.laser_clock_jumps},
          {"odometry_extrapolated", s.extrapolated},
          {"odometry_messages", s.odometry_messages},
          {"odometry_pairing", o.pairing == OdometryPairing::kLatest ? "latest" : "interpolate"},
          {"odometry_backwards", s.odometry.backwards},
          {"odometry_gaps", s.odometry.gaps},
          {"odometry_clock_jumps", s.odometry.clock_jumps},
          {"laser_time_offset", fit},
          {"robot_poses_published", robot_pose ? robot_pose->published() : 0},
          {"rejected_messages", s.rejected},
          {"lost_out_of_memory", s.out_of_memory}};
}

NodeCounters counters_of(const LiveInputStats& s, const LiveInputOptions& o) {
  NodeCounters c;
  c.scans_received = s.laser_messages;
  c.scans_dropped = s.dropped;
  c.messages_rejected = s.rejected;
  c.scans_without_odometry = scans_without_odometry(s);
  c.time_backwards = s.laser_backwards + s.odometry.backwards;
  c.odometry_gaps = s.odometry.gaps;
  c.clock_jumps = s.laser_clock_jumps + s.odometry.clock_jumps;
  c.time_offset_fitted = s.time_offset.valid;
  c.laser_time_offset_fit_s = o.laser_time_offset_s + s.time_offset.offset_s;
  return c;
}

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", v);
  return text;
}

// Throws naming the option when --idle-exit or --laser-offset is unusable:
// the idle time is finite and >= 0; the laser offset is a mounting offset,
// finite, |X|, |Y| <= kMaxLaserOffset_m (10 m, the filter's limit) and
// |THETA| <= 2 pi (3.1416 for a laser facing backwards; normalised when used).
void check_live_args(const LiveArgs& a) {
  if (!std::isfinite(a.idle_exit_s) || a.idle_exit_s < 0)
    throw std::runtime_error("--idle-exit must be a number of seconds >= 0 (0: never), got " +
                             number(a.idle_exit_s));
  const double offset = a.input.laser_time_offset_s;
  if (!std::isfinite(offset) || std::fabs(offset) > 10.0)
    throw std::runtime_error("--laser-time-offset must be a number of seconds within [-10, 10], got " + number(offset));
  const double wait = a.input.odometry_wait_s;
  if (!std::isfinite(wait) || wait < 0 || wait > 10.0)
    throw std::runtime_error("--odometry-wait must be a number of seconds in [0, 10], got " + number(wait));
  const double extrapolation = a.input.odometry.max_extrapolation_s;
  if (!std::isfinite(extrapolation) || extrapolation < 0 || extrapolation > a.input.odometry.max_gap_s)
    throw std::runtime_error("--max-extrapolation must be a number of seconds in [0, " +
                             number(a.input.odometry.max_gap_s) + "], got " + number(extrapolation));
  if (a.laser_offset.empty()) return;
  const double x = a.laser_offset[0], y = a.laser_offset[1], theta = a.laser_offset[2];
  const bool finite = std::isfinite(x) && std::isfinite(y) && std::isfinite(theta);
  if (!finite || std::fabs(x) > kMaxLaserOffset_m || std::fabs(y) > kMaxLaserOffset_m ||
      std::fabs(theta) > 2 * kPi)
    throw std::runtime_error("--laser-offset X Y THETA must be finite with |X|, |Y| <= 10 m and |THETA| <= 2 pi rad, got " +
                             number(x) + " " + number(y) + " " + number(theta));
}

void run_live(LiveArgs a) {
  check_live_args(a);
  const SlamConfig config = build_config(a.slam);
  prepare_output_dir(a.out_dir);
  if (!a.laser_offset.empty())
    a.input.laser_offset = {a.laser_offset[0], a.laser_offset[1], normalize_angle(a.laser_offset[2])};
  a.input.lcm_url = a.publish_options.lcm_url;
  a.input.pairing = a.pairing == "latest" ? OdometryPairing::kLatest : OdometryPairing::kInterpolate;
  std::unique_ptr<SlamPublisher> publisher;
  if (!a.no_publish) publisher = std::make_unique<SlamPublisher>(a.publish_options);
  MappingSession session(config, std::move(publisher), "live");
  std::unique_ptr<RobotPosePublisher> robot_pose;  // outlives `input`, whose thread calls it
  if (!a.no_publish) {
    robot_pose = std::make_unique<RobotPosePublisher>(a.publish_options.lcm_url,
                                                      a.publish_options.channel_prefix + "ROBOT_POSE",
                                                      MotionNoise{config.srr, config.srt, config.str, config.stt});
    a.input.on_odometry = [p = robot_pose.get()](const OdometryMessage& m, bool restarted) {
      p->on_odometry(m, restarted);
    };
  }
  LiveInput input(a.input);
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  if (!a.slam.quiet)
    std::printf("live: laser on %s, odometry on %s, %d particles, %d threads%s\n", a.input.laser_channel.c_str(),
                a.input.odometry_channel.c_str(), config.particles, session.filter().threads(),
                a.idle_exit_s > 0 ? (", exits after " + number(a.idle_exit_s) + " s without a scan").c_str()
                                  : ", Ctrl-C ends the run");
  std::fflush(stdout);

  LaserScan scan;
  Stopwatch since_scan;  // the idle time counts from the start
  int64_t rejected_reported = 0;
  while (!g_stop) {
    if (input.next(scan, 0.1)) {
      const size_t updates_before = session.filter().stats().updates;
      if (!session.process(scan, counters_of(input.stats(), a.input))) break;  // out of memory: see finish()
      if (session.filter().stats().updates > updates_before) {
        const ParticleFilter& f = session.filter();
        const Pose2 best = f.particles()[f.best_index()].pose;
        input.report_update(scan.timestamp_s, best);
        if (robot_pose)
          robot_pose->set_correction(static_cast<int>(f.stats().updates),
                                     {best, particle_covariance(f.particles(), f.weights())}, scan.odometry);
      }
      since_scan.restart();
      if (session.save_due(a.save_every_s)) session.save(a.out_dir, source_summary(input.stats(), a.input, robot_pose.get()));
    } else if (a.idle_exit_s > 0 &&
               since_scan.seconds() > a.idle_exit_s) {
      break;
    }
    const LiveInputStats s = input.stats();
    if (s.rejected > rejected_reported && !a.slam.quiet) {
      if (rejected_reported < 10) std::fprintf(stderr, "warning: ignored a message (%s)\n", s.last_rejection.c_str());
      rejected_reported = s.rejected;
    }
  }
  const LiveInputStats s = input.stats();
  session.finish(a.out_dir, source_summary(s, a.input, robot_pose.get()), counters_of(s, a.input));
  if (!a.slam.quiet) {
    std::printf("%lld laser messages, %lld dropped while busy, %lld without odometry, %lld rejected\n",
                static_cast<long long>(s.laser_messages), static_cast<long long>(s.dropped),
                static_cast<long long>(scans_without_odometry(s)), static_cast<long long>(s.rejected));
    if (s.time_offset.valid)
      std::printf("laser time offset: %.3f s fits the scan matches best (applied %.3f s, %zu update pairs)\n",
                  a.input.laser_time_offset_s + s.time_offset.offset_s, a.input.laser_time_offset_s,
                  s.time_offset.pairs);
    session.print_outcome(a.out_dir);
  }
}

}  // namespace

void add_live_command(CLI::App& app) {
  auto args = std::make_shared<LiveArgs>();
  CLI::App* cmd = app.add_subcommand("live", "map online from LCM laser and odometry");
  cmd->add_option("--out", args->out_dir, "output directory, written at the end (and with --save-every)")->required();
  add_save_every_option(cmd, args->save_every_s);
  add_slam_options(cmd, args->slam);
  cmd->add_option("--laser-channel", args->input.laser_channel, "bot_core.planar_lidar_t channel")
      ->capture_default_str();
  cmd->add_option("--odom-channel", args->input.odometry_channel, "bot_core.pose_t odometry channel")
      ->capture_default_str();
  cmd->add_option("--laser-offset", args->laser_offset, "laser pose in the robot frame: X Y THETA (m, m, rad)")
      ->expected(3);
  cmd->add_option("--laser-time-offset", args->input.laser_time_offset_s,
                  "seconds added to each scan's stamp to put it on the odometry's clock (summary.json "
                  "reports the offset that fits the scan matches best)")
      ->capture_default_str();
  cmd->add_option("--odometry-pairing", args->pairing,
                  "interpolate: odometry at each scan's time; latest: the latest odometry message")
      ->check(CLI::IsMember({"interpolate", "latest"}))
      ->capture_default_str();
  cmd->add_option("--odometry-wait", args->input.odometry_wait_s,
                  "seconds a scan waits for odometry after its time before it is extrapolated or dropped")
      ->capture_default_str();
  cmd->add_option("--max-extrapolation", args->input.odometry.max_extrapolation_s,
                  "seconds past the newest odometry a scan may be extrapolated")
      ->capture_default_str();
  cmd->add_option("--max-pending", args->input.max_pending,
                  "scans kept while an update runs; older ones are dropped")
      ->capture_default_str()->check(at_least_one());
  cmd->add_option("--idle-exit", args->idle_exit_s,
                  "end the run after this many seconds without a scan, from the start too (default 0: never)");
  cmd->add_flag("--no-publish", args->no_publish, "do not publish the map, pose, particles and status");
  add_publish_options(cmd, args->publish_options);
  cmd->callback([args] { run_live(*args); });
}

}  // namespace rbpf
