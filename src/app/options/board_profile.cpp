#include "app/options/board_profile.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>

#include "app/options/byte_size.h"
#include "app/options/config_fields.h"

namespace fs = std::filesystem;

namespace rbpf {
namespace {

[[noreturn]] void fail(const std::string& source, const std::string& what) {
  throw std::runtime_error(source + ": " + what);
}

// The profile's own keys; anything else is a typo and an error.
const std::vector<std::string>& known_keys() {
  static const std::vector<std::string> keys = {
      "name", "description", "arch", "notes", "cores", "hardware_threads", "ram_bytes",
      "memory_budget_bytes", "default_particles", "max_particles", "threads", "config"};
  return keys;
}

// Keys of SlamConfig that the profile sets from its top-level fields, or that
// belong to a run rather than a board: not allowed inside "config".
const std::vector<std::string>& reserved_config_keys() {
  static const std::vector<std::string> keys = {"particles", "threads", "memory_budget_bytes",
                                                "seed"};
  return keys;
}

const nlohmann::json& required(const nlohmann::json& j, const std::string& key,
                               const std::string& source) {
  if (!j.contains(key)) fail(source, "missing '" + key + "'");
  return j.at(key);
}

int get_int(const nlohmann::json& j, const std::string& key, const std::string& source) {
  const nlohmann::json& v = required(j, key, source);
  if (!v.is_number_integer() || v.get<int64_t>() < 0 || v.get<int64_t>() > 1000000)
    fail(source, "'" + key + "' must be a non-negative integer, got " + v.dump());
  return v.get<int>();
}

// An integer of bytes or a string such as "1200MiB".
uint64_t get_bytes(const nlohmann::json& j, const std::string& key, const std::string& source) {
  const nlohmann::json& v = required(j, key, source);
  if (v.is_number_integer() && v.get<int64_t>() >= 0) return v.get<uint64_t>();
  if (v.is_string()) {
    try {
      return parse_byte_size(v.get<std::string>());
    } catch (const std::invalid_argument& e) {
      fail(source, "'" + key + "': " + e.what());
    }
  }
  fail(source, "'" + key + "' must be a byte count or a size such as \"1GiB\", got " + v.dump());
}

std::string get_string(const nlohmann::json& j, const std::string& key, const std::string& source,
                       const std::string& fallback) {
  if (!j.contains(key)) return fallback;
  if (!j.at(key).is_string()) fail(source, "'" + key + "' must be a string, got " + j.at(key).dump());
  return j.at(key).get<std::string>();
}

void check(bool ok, const std::string& source, const std::string& what) {
  if (!ok) fail(source, what);
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const std::string& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

BoardProfile parse_profile(const nlohmann::json& j, const std::string& source,
                           const std::string& stem) {
  if (!j.is_object()) fail(source, "expected a JSON object");
  for (auto it = j.begin(); it != j.end(); ++it) {
    const auto& keys = known_keys();
    if (std::find(keys.begin(), keys.end(), it.key()) == keys.end())
      fail(source, "unknown key '" + it.key() + "' (known: " + join(keys) + ")");
  }
  BoardProfile b;
  b.source = source;
  b.name = get_string(j, "name", source, stem);
  b.description = get_string(j, "description", source, "");
  b.arch = get_string(j, "arch", source, "");
  get_string(j, "notes", source, "");  // free text for people; checked to be a string
  b.cores = get_int(j, "cores", source);
  b.hardware_threads = get_int(j, "hardware_threads", source);
  b.ram_bytes = get_bytes(j, "ram_bytes", source);
  b.memory_budget_bytes = get_bytes(j, "memory_budget_bytes", source);
  b.default_particles = get_int(j, "default_particles", source);
  b.max_particles = get_int(j, "max_particles", source);
  b.threads = get_int(j, "threads", source);
  if (j.contains("config")) b.config = j.at("config");

  check(b.cores >= 1, source, "'cores' must be >= 1");
  check(b.hardware_threads >= b.cores, source, "'hardware_threads' must be >= 'cores'");
  check(b.threads <= b.hardware_threads, source,
        "'threads' must be <= 'hardware_threads' (0 = all of them)");
  check(b.ram_bytes > 0, source, "'ram_bytes' must be > 0");
  check(b.memory_budget_bytes > 0 && b.memory_budget_bytes <= b.ram_bytes, source,
        "'memory_budget_bytes' must be > 0 and <= 'ram_bytes'");
  check(b.default_particles >= 1, source, "'default_particles' must be >= 1");
  check(b.max_particles >= b.default_particles, source,
        "'max_particles' must be >= 'default_particles'");
  check(b.config.is_object(), source, "'config' must be an object of parameters");
  for (const std::string& k : reserved_config_keys())
    check(!b.config.contains(k), source,
          "'config' must not set '" + k + "' (the profile's top-level fields set particles, "
          "threads and the memory budget; the seed belongs to the run)");
  // Catch bad overrides now, naming this file, rather than at `map` time.
  SlamConfig scratch;
  apply_config_json(b.config, scratch, source + ": config");
  apply_board_profile(b, scratch);
  const std::vector<std::string> errors = scratch.validate();
  if (!errors.empty()) fail(source, "'config' gives an invalid configuration: " + join(errors));
  return b;
}

}  // namespace

BoardProfile load_board_profile(const std::string& name_or_path, const std::string& board_dir) {
  const bool is_path = name_or_path.find('/') != std::string::npos ||
                       fs::path(name_or_path).extension() == ".json";
  fs::path file;
  if (is_path) {
    file = name_or_path;
  } else {
    if (board_dir.empty())
      throw std::runtime_error("--board " + name_or_path +
                               ": no board directory found (looked in: " +
                               join(board_dir_candidates()) + "; set RBPF_BOARD_DIR)");
    if (!fs::is_directory(board_dir))
      throw std::runtime_error("--board " + name_or_path + ": board directory " + board_dir +
                               " does not exist");
    file = fs::path(board_dir) / (name_or_path + ".json");
    if (!fs::exists(file))
      throw std::runtime_error("unknown board '" + name_or_path + "': no " + file.string() +
                               " (known: " + join(list_boards(board_dir)) + ")");
  }
  const std::string source = file.string();
  const nlohmann::json j = read_json_file(source, "board profile", /*allow_comments=*/false);
  return parse_profile(j, source, file.stem().string());
}

void apply_board_profile(const BoardProfile& board, SlamConfig& config) {
  apply_config_json(board.config, config, board.source + ": config");
  config.threads = board.threads;
  config.particles = std::min(board.default_particles, board.max_particles);
  config.memory_budget_bytes = board.memory_budget_bytes;
}

std::string describe_board_profile(const BoardProfile& b) {
  char line[512];
  std::snprintf(line, sizeof line,
                "board %s (%s): %d threads, %d particles (max %d), memory budget %.0f MiB, "
                "config %s",
                b.name.c_str(), b.source.c_str(), b.threads,
                std::min(b.default_particles, b.max_particles), b.max_particles,
                b.memory_budget_bytes / 1048576.0, b.config.dump().c_str());
  return line;
}

std::vector<std::string> board_dir_candidates() {
  std::vector<std::string> dirs;
  if (const char* env = std::getenv("RBPF_BOARD_DIR"); env && *env) dirs.emplace_back(env);
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);  // qemu-user maps it too
  if (!ec) dirs.push_back((exe.parent_path().parent_path() / "share" / "rbpf-slam" / "board").string());
#ifdef RBPF_SOURCE_BOARD_DIR
  dirs.emplace_back(RBPF_SOURCE_BOARD_DIR);
#endif
  return dirs;
}

std::string find_board_dir() {
  // An explicit RBPF_BOARD_DIR is used as given, so a typo in it is reported
  // instead of silently falling back to another directory.
  if (const char* env = std::getenv("RBPF_BOARD_DIR"); env && *env) return env;
  for (const std::string& d : board_dir_candidates()) {
    std::error_code ec;
    if (fs::is_directory(d, ec)) return d;
  }
  return "";
}

std::vector<std::string> list_boards(const std::string& board_dir) {
  std::vector<std::string> names;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(board_dir, ec))
    if (e.path().extension() == ".json") names.push_back(e.path().stem().string());
  std::sort(names.begin(), names.end());
  return names;
}

}  // namespace rbpf
