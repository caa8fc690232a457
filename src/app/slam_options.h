// The filter options `map` and `live` share, and the one place they become a
// SlamConfig: defaults <- --config file <- --board profile <- --set <- flags.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/slam_config.h"
#include "lcm/slam_publisher.h"

namespace rbpf {

struct SlamOptions {
  std::string config_file, board, memory_budget;
  std::vector<std::string> assignments;
  int particles = -1, threads = -1;
  int64_t seed = -1;
  bool quiet = false;
};

void add_slam_options(CLI::App* cmd, SlamOptions& options);

// --lcm-url, --channel-prefix, --map-every, --keyframe-every, --max-particles-sent.
void add_publish_options(CLI::App* cmd, PublishOptions& options);

// Throws std::runtime_error listing every invalid value.
SlamConfig build_config(const SlamOptions& options);

}  // namespace rbpf
