// Board profiles: what a small computer can give the filter (threads, memory,
// particles), as plain JSON data in board/NAME.json, applied with
// `rbpf-slam map --board NAME`. The numbers and how they were chosen are in
// docs/BOARDS.md.
//
// Precedence: defaults < config file < board profile < --set < the
// --particles/--threads/--seed/--memory-budget options.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/slam_config.h"

namespace rbpf {

struct BoardProfile {
  std::string name;         // "odroid-x2"
  std::string description;  // "Hardkernel Odroid X2 (Exynos 4412, ...)"
  std::string arch;         // Debian architecture of its build: armhf, arm64, amd64
  std::string source;       // the file it was read from
  int cores = 0;            // physical cores
  int hardware_threads = 0; // cores x SMT ways
  uint64_t ram_bytes = 0;
  uint64_t memory_budget_bytes = 0;  // what the filter may use (SlamConfig::memory_budget_bytes)
  int default_particles = 0;
  int max_particles = 0;    // the profile never asks for more (docs/BOARDS.md)
  int threads = 0;          // worker threads to use (0 = all hardware threads)
  nlohmann::json config = nlohmann::json::object();  // further SlamConfig overrides
};

// Reads a profile: a name ("odroid-x2" -> BOARD_DIR/odroid-x2.json) or a path
// (anything with a '/' or ending in ".json"). Sizes may be integers of bytes
// or strings such as "1200MiB". Throws std::runtime_error("FILE: ...") naming
// the key for a missing, mistyped or inconsistent value, and listing the known
// boards for an unknown name.
BoardProfile load_board_profile(const std::string& name_or_path, const std::string& board_dir);

// Applies the "config" overrides (which may not set particles, threads or the
// budget), then sets config's threads, particles (default_particles, capped at
// max_particles) and memory_budget_bytes from the profile's top-level fields.
void apply_board_profile(const BoardProfile& board, SlamConfig& config);

// One line for the log: "board odroid-x2 (FILE): 4 threads, 30 particles
// (max 150), memory budget 1200 MiB, config {}".
std::string describe_board_profile(const BoardProfile& board);

// The board directory: $RBPF_BOARD_DIR, else <exe>/../share/rbpf-slam/board
// (the installed layout), else the source tree's board/ (running from a build
// directory). The first that exists; empty if none does.
std::string find_board_dir();
// The places find_board_dir() looks, in order, for error messages.
std::vector<std::string> board_dir_candidates();

// Names of the profiles in a directory ("eeepc-1015", ...), sorted.
std::vector<std::string> list_boards(const std::string& board_dir);

}  // namespace rbpf
