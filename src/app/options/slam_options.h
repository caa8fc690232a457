// The filter options `map` and `live` share, and the one place they become a
// SlamConfig: defaults <- --preset <- --config file <- --board profile <- --set <- flags.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/slam_config.h"
#include "lcm/slam_publisher.h"

namespace rbpf {

struct SlamOptions {
  std::string preset, config_file, board, memory_budget;
  std::vector<std::string> assignments;
  std::optional<int> particles, threads;  // empty: not given
  std::optional<std::string> seed;        // checked by parse_seed()
  bool quiet = false;
};

void add_slam_options(CLI::App* cmd, SlamOptions& options);

// The check of a count option (--map-every, --max-pending, ...): an integer
// >= 1, else "--OPTION: must be an integer >= 1, got TEXT".
CLI::Validator at_least_one();

// --save-every SECONDS (map and live): write the outputs every that many
// seconds while running, atomically (0, the default: only at the end).
void add_save_every_option(CLI::App* cmd, double& save_every_s);

// --lcm-url, --channel-prefix, --map-every, --keyframe-every, --max-particles-sent.
void add_publish_options(CLI::App* cmd, PublishOptions& options);

// Throws std::runtime_error listing every invalid value.
SlamConfig build_config(const SlamOptions& options);

// A seed as written on the command line: decimal digits only, 0 to
// 18446744073709551615 exactly. Throws std::runtime_error naming `option`.
uint64_t parse_seed(const std::string& text, const std::string& option);

}  // namespace rbpf
