#include "app/options/slam_options.h"

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <stdexcept>

#include "app/options/board_profile.h"
#include "app/options/byte_size.h"
#include "app/options/config_fields.h"

namespace rbpf {
namespace {

// The value of a count flag that was given; a negative one is an error naming it.
int given_count(int value, const char* option) {
  if (value < 0) throw std::runtime_error(std::string(option) + " must not be negative, got " + std::to_string(value));
  return value;
}

}  // namespace

uint64_t parse_seed(const std::string& text, const std::string& option) {
  constexpr uint64_t kMax = std::numeric_limits<uint64_t>::max();
  const std::runtime_error bad(option + " must be an integer from 0 to " + std::to_string(kMax) + ", got '" +
                               text + "'");
  if (text.empty()) throw bad;
  uint64_t value = 0;
  for (const char ch : text) {
    if (ch < '0' || ch > '9') throw bad;
    const uint64_t digit = static_cast<uint64_t>(ch - '0');
    if (value > (kMax - digit) / 10) throw bad;  // value * 10 + digit would overflow
    value = value * 10 + digit;
  }
  return value;
}

void add_slam_options(CLI::App* cmd, SlamOptions& o) {
  cmd->add_option("--particles", o.particles, "number of particles (default 30)");
  cmd->add_option("--threads", o.threads, "worker threads (default: all cores)");
  cmd->add_option("--seed", o.seed, "run seed (default 0)");
  cmd->add_option("--memory-budget", o.memory_budget,
                  "cap the particles to fit, e.g. 1GiB, 512MiB (default: none)");
  cmd->add_option("--preset", o.preset, "parameter preset: gmapping (GMapping's parameters, no loop closure)");
  cmd->add_option("--config", o.config_file, "JSON file of parameters");
  cmd->add_option("--board", o.board, "board profile: odroid-x2, eeepc-1015, raspberry-pi-4 or a JSON file");
  cmd->add_option("--set", o.assignments, "set a parameter, e.g. --set sigma=0.05");
  cmd->add_flag("--quiet", o.quiet, "print nothing but warnings and errors");
}

CLI::Validator at_least_one() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        char* end = nullptr;
        errno = 0;
        const long long value = std::strtoll(text.c_str(), &end, 10);
        if (end == text.c_str() || *end != '\0' || errno == ERANGE || value < 1)
          return "must be an integer >= 1, got " + text;
        return "";
      },
      "INT>=1");
}

void add_save_every_option(CLI::App* cmd, double& save_every_s) {
  cmd->add_option("--save-every", save_every_s,
                  "also write the outputs every SECONDS while running, each file atomically (0: only at the end)")
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            char* end = nullptr;
            const double v = std::strtod(text.c_str(), &end);
            if (text.empty() || *end != '\0' || !std::isfinite(v) || v < 0.0 || v > 1e6)
              return "must be a number of seconds in [0, 1e6], got " + text;
            return {};
          },
          "SECONDS"));
}

void add_publish_options(CLI::App* cmd, PublishOptions& o) {
  cmd->add_option("--lcm-url", o.lcm_url,
                  "LCM URL (default: $LCM_DEFAULT_URL, else udpm://239.255.76.67:7667?ttl=0)");
  cmd->add_option("--channel-prefix", o.channel_prefix, "prefix of the published channels")
      ->capture_default_str();
  cmd->add_option("--map-every", o.map_every_updates, "publish the map every N filter updates")
      ->capture_default_str()->check(at_least_one());
  cmd->add_option("--keyframe-every", o.keyframe_every_maps, "send the whole map every N published maps")
      ->capture_default_str()->check(at_least_one());
  cmd->add_option("--max-particles-sent", o.max_particles_sent, "cap of the published particle cloud")
      ->capture_default_str()->check(at_least_one());
}

SlamConfig build_config(const SlamOptions& a) {
  SlamConfig c;
  if (!a.preset.empty()) {
    try {
      apply_preset(a.preset, c);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(std::string("--preset: ") + e.what());
    }
  }
  if (!a.config_file.empty()) apply_config_file(a.config_file, c);
  if (!a.board.empty()) {
    const BoardProfile board = load_board_profile(a.board, find_board_dir());
    apply_board_profile(board, c);
    if (!a.quiet) std::printf("%s\n", describe_board_profile(board).c_str());
  }
  for (const std::string& s : a.assignments) apply_config_assignment(s, c);
  if (a.particles) c.particles = given_count(*a.particles, "--particles");
  if (a.threads) c.threads = given_count(*a.threads, "--threads");
  if (a.seed) c.seed = parse_seed(*a.seed, "--seed");
  if (!a.memory_budget.empty()) {
    try {
      c.memory_budget_bytes = parse_byte_size(a.memory_budget);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(std::string("--memory-budget ") + e.what());
    }
  }
  const std::vector<std::string> errors = c.validate();
  if (!errors.empty()) {
    std::string msg = "invalid configuration:";
    for (const std::string& e : errors) msg += "\n  " + e;
    throw std::runtime_error(msg);
  }
  return c;
}

}  // namespace rbpf
