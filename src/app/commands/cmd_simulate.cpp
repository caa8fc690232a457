// rbpf-slam simulate [--world NAME] --out LOG [drift options]: a CARMEN log
// from a built-in world.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <stdexcept>
#include <vector>

#include "app/commands/commands.h"
#include "app/options/slam_options.h"
#include "sim/simulator.h"

namespace rbpf {
namespace {

struct SimulateArgs {
  SimulatorOptions options;
  std::string out, ground_truth, relations;
  std::optional<std::string> seed;  // parse_seed(); empty: options.seed's default
  std::optional<std::string> laser_offset;  // "X,Y,THETA"; empty: options.laser_offset's default
};

// "X,Y,THETA" -> a pose; throws naming the option unless it is three numbers.
Pose2 parse_laser_offset(const std::string& text) {
  Pose2 pose;
  double* fields[] = {&pose.x, &pose.y, &pose.theta};
  size_t at = 0;
  for (size_t i = 0; i < 3; ++i) {
    const size_t end = i < 2 ? text.find(',', at) : text.size();
    const std::string field = end == std::string::npos ? "" : text.substr(at, end - at);
    size_t used = 0;
    bool ok = !field.empty();
    try {
      if (ok) *fields[i] = std::stod(field, &used);
    } catch (const std::exception&) {
      ok = false;
    }
    if (!ok || used != field.size() || (i == 2 && end != text.size()))
      throw std::runtime_error("--laser-offset: expected X,Y,THETA (three numbers, m, m, rad), got '" + text + "'");
    at = end + 1;
  }
  return pose;
}

// "dir/name.clf" -> "dir/name" + suffix
std::string sibling(const std::string& log, const std::string& suffix) {
  std::filesystem::path p(log);
  return (p.parent_path() / p.stem()).string() + suffix;
}

// Whether two paths name one file: the same absolute, lexically normal path
// with the symlinks that exist resolved, or (both existing) the same inode.
bool same_file(const std::string& a, const std::string& b) {
  namespace fs = std::filesystem;
  const auto key = [](const std::string& p) {
    std::error_code ec;
    const fs::path abs = fs::absolute(p, ec).lexically_normal();
    const fs::path canonical = fs::weakly_canonical(abs, ec);
    return ec ? abs : canonical;
  };
  std::error_code ec;
  return key(a) == key(b) || fs::equivalent(a, b, ec);
}

struct OutputFile {
  std::string option, path;
};

// Throws naming both options when two of the outputs are one file (each
// would overwrite the other).
void check_distinct(const std::vector<OutputFile>& files) {
  for (size_t i = 0; i < files.size(); ++i)
    for (size_t j = i + 1; j < files.size(); ++j)
      if (same_file(files[i].path, files[j].path))
        throw std::runtime_error(files[i].option + " and " + files[j].option + " name the same file: " +
                                 files[j].path);
}

void run_simulate(SimulateArgs& a) {
  if (a.seed) a.options.seed = parse_seed(*a.seed, "--seed");
  if (a.laser_offset) a.options.laser_offset = parse_laser_offset(*a.laser_offset);
  const char* gt_option = a.ground_truth.empty() ? "--ground-truth (by default LOG.gt.txt)" : "--ground-truth";
  const char* rel_option = a.relations.empty() ? "--relations (by default LOG.relations)" : "--relations";
  if (a.ground_truth.empty()) a.ground_truth = sibling(a.out, ".gt.txt");
  if (a.relations.empty()) a.relations = sibling(a.out, ".relations");
  check_distinct({{"--out", a.out}, {gt_option, a.ground_truth}, {rel_option, a.relations}});
  const std::filesystem::path dir = std::filesystem::path(a.out).parent_path();
  if (!dir.empty()) std::filesystem::create_directories(dir);
  const SimulationSummary s = simulate(a.options, a.out, a.ground_truth, a.relations);
  std::printf("world '%s': %zu scans, %.1f s, %.1f m driven\n", a.options.world.c_str(), s.scans,
              s.duration_s, s.path_length_m);
  std::printf("log: %s\nground truth: %s\nrelations: %s (%zu)\n", a.out.c_str(),
              a.ground_truth.c_str(), a.relations.c_str(), s.relations);
}

}  // namespace

void add_simulate_command(CLI::App& app) {
  auto args = std::make_shared<SimulateArgs>();
  CLI::App* cmd = app.add_subcommand("simulate", "write a CARMEN log of a robot in a built-in world");
  std::string worlds;
  for (const std::string& w : world_names()) worlds += (worlds.empty() ? "" : ", ") + w;
  cmd->add_option("--world", args->options.world, "world: " + worlds)->capture_default_str();
  cmd->add_option("--out", args->out, "CARMEN log to write")->required();
  cmd->add_option("--ground-truth", args->ground_truth, "true trajectory (default LOG.gt.txt)");
  cmd->add_option("--relations", args->relations, "relations file (default LOG.relations)");
  cmd->add_option("--seed", args->seed,
                  "noise seed, 0 to 18446744073709551615 (default " + std::to_string(args->options.seed) + ")");
  cmd->add_option("--duration", args->options.duration_s, "seconds of driving")->capture_default_str();
  cmd->add_option("--scan-rate", args->options.scan_rate_hz, "laser scans per second (e.g. 40 for a fast laser)")
      ->type_name("HZ")
      ->capture_default_str();
  cmd->add_option("--beams", args->options.beams, "beams per scan, over --fov-deg")->capture_default_str();
  cmd->add_option("--fov-deg", args->options.fov_deg,
                  "the laser's field of view, (0, 360]; other than 180 writes ROBOTLASER1 lines")
      ->type_name("DEG")
      ->capture_default_str();
  SimulatorOptions& o = args->options;
  cmd->add_option("--odom-rot-bias", o.odom_rot_bias_per_m,
                  "systematic odometry heading drift per metre driven, -0.1 to 0.1 "
                  "(e.g. 0.002: ~26 degrees after a big-loop lap)")
      ->type_name("RAD_PER_M")
      ->capture_default_str();
  cmd->add_option("--odom-scale-error", o.odom_scale_error,
                  "odometry reports (1 + E) times the distance driven, -0.5 to 0.5")
      ->type_name("E")
      ->capture_default_str();
  cmd->add_option("--turn-loss-deg", o.turn_loss_deg,
                  "wheel slip: the odometry loses DEG (0 to 180) of rotation in the first "
                  "turn at --turn-loss-min-rate or faster, later turns are exact")
      ->type_name("DEG")
      ->capture_default_str();
  cmd->add_option("--turn-loss-min-rate", o.turn_loss_min_rate,
                  "true turn rate that makes a turn fast for --turn-loss-deg (the robot "
                  "turns at most 0.6 rad/s)")
      ->type_name("RAD_PER_S")
      ->capture_default_str();
  cmd->add_option("--odom-rate", o.odom_rate_hz,
                  "also write the odometry as its own stream of ODOM lines at this rate, exact times "
                  "(0: none; e.g. 50)")
      ->type_name("HZ")
      ->capture_default_str();
  cmd->add_option("--odom-phase", o.odom_phase_s,
                  "time of the ODOM lines after a whole number of periods from the first scan, in [0, 1 / HZ)")
      ->type_name("S")
      ->capture_default_str();
  cmd->add_option("--odom-latency", o.odom_latency_s,
                  "every odometry pose written (each scan's, each ODOM line's) is that of S seconds "
                  "before its time stamp, -1 to 1 (> 0: the odometry lags the laser, < 0: it runs ahead; "
                  "corrected by laser_time_offset_s = S)")
      ->type_name("S")
      ->capture_default_str();
  cmd->add_option("--turn-loss-fraction", o.turn_loss_fraction,
                  "every turn at --turn-loss-min-rate or faster loses a random fraction of its rotation, "
                  "drawn per turn in (0, F], F 0 to 0.9 (e.g. 0.3)")
      ->type_name("F")
      ->capture_default_str();
  cmd->add_option("--slip-rate", o.slip_rate_per_min,
                  "wheel slip episodes per minute, 0 to 60: each reports --slip-m of forward motion more or "
                  "less (random sign) than driven, over 0.5 s")
      ->type_name("PER_MIN")
      ->capture_default_str();
  cmd->add_option("--slip-m", o.slip_m, "metres of motion one slip episode adds or misses, (0, 5]")
      ->type_name("M")
      ->capture_default_str();
  std::string modes;
  for (const std::string& m : odometry_mode_names()) modes += (modes.empty() ? "" : ", ") + m;
  cmd->add_option("--odom", o.odometry,
                  "odometry: " + modes + " (none: every odometry pose written is the first pose)")
      ->type_name("MODE")
      ->capture_default_str();
  cmd->add_option("--laser-offset", args->laser_offset,
                  "the laser's mounting pose in the robot frame, X,Y,THETA (m, m, rad; |X|, |Y| <= 2), "
                  "written into the laser poses; the ground truth stays the robot's pose")
      ->type_name("X,Y,THETA")
      ->default_str("0,0,0");
  cmd->callback([args] { run_simulate(*args); });
}

}  // namespace rbpf
