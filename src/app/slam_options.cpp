#include "app/slam_options.h"

#include <cstdio>
#include <stdexcept>

#include "app/board_profile.h"
#include "app/byte_size.h"
#include "app/config_fields.h"

namespace rbpf {

void add_slam_options(CLI::App* cmd, SlamOptions& o) {
  cmd->add_option("--particles", o.particles, "number of particles (default 30)");
  cmd->add_option("--threads", o.threads, "worker threads (default: all cores)");
  cmd->add_option("--seed", o.seed, "run seed (default 0)");
  cmd->add_option("--memory-budget", o.memory_budget,
                  "cap the particles to fit, e.g. 1GiB, 512MiB (default: none)");
  cmd->add_option("--config", o.config_file, "JSON file of parameters");
  cmd->add_option("--board", o.board, "board profile: odroid-x2, eeepc-1015, raspberry-pi-4 or a JSON file");
  cmd->add_option("--set", o.assignments, "set a parameter, e.g. --set sigma=0.05");
  cmd->add_flag("--quiet", o.quiet, "print nothing but warnings and errors");
}

void add_publish_options(CLI::App* cmd, PublishOptions& o) {
  cmd->add_option("--lcm-url", o.lcm_url,
                  "LCM URL (default: $LCM_DEFAULT_URL, else udpm://239.255.76.67:7667?ttl=0)");
  cmd->add_option("--channel-prefix", o.channel_prefix, "prefix of the published channels")
      ->capture_default_str();
  cmd->add_option("--map-every", o.map_every_updates, "publish the map every N filter updates")
      ->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--keyframe-every", o.keyframe_every_maps, "send the whole map every N published maps")
      ->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--max-particles-sent", o.max_particles_sent, "cap of the published particle cloud")
      ->capture_default_str()->check(CLI::PositiveNumber);
}

SlamConfig build_config(const SlamOptions& a) {
  SlamConfig c;
  if (!a.config_file.empty()) apply_config_file(a.config_file, c);
  if (!a.board.empty()) {
    const BoardProfile board = load_board_profile(a.board, find_board_dir());
    apply_board_profile(board, c);
    if (!a.quiet) std::printf("%s\n", describe_board_profile(board).c_str());
  }
  for (const std::string& s : a.assignments) apply_config_assignment(s, c);
  if (a.particles >= 0) c.particles = a.particles;
  if (a.threads >= 0) c.threads = a.threads;
  if (a.seed >= 0) c.seed = static_cast<uint64_t>(a.seed);
  if (!a.memory_budget.empty()) c.memory_budget_bytes = parse_byte_size(a.memory_budget);
  const std::vector<std::string> errors = c.validate();
  if (!errors.empty()) {
    std::string msg = "invalid configuration:";
    for (const std::string& e : errors) msg += "\n  " + e;
    throw std::runtime_error(msg);
  }
  return c;
}

}  // namespace rbpf
