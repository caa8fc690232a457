#include "app/options/config_fields.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <variant>
#include <vector>

#include "core/slam_config.h"

namespace rbpf {
namespace {

using Field = ConfigField;

const std::vector<Field>& fields() { return config_fields(); }

const Field* find_field(const std::string& name) { return find_config_field(name); }

std::string known_names() {
  std::string s;
  for (const Field& f : fields()) s += std::string(s.empty() ? "" : ", ") + f.name;
  return s;
}

[[noreturn]] void fail(const std::string& source, const std::string& what) {
  throw std::runtime_error(source + ": " + what);
}

void set_from_json(const Field& f, const nlohmann::json& v, SlamConfig& c,
                   const std::string& source) {
  const std::string key = f.name;
  std::visit(
      [&](auto member) {
        using T = std::decay_t<decltype(c.*member)>;
        if constexpr (std::is_same_v<T, bool>) {
          if (!v.is_boolean()) fail(source, "'" + key + "' must be true or false, got " + v.dump());
          c.*member = v.get<bool>();
        } else if constexpr (std::is_same_v<T, double>) {
          if (!v.is_number()) fail(source, "'" + key + "' must be a number, got " + v.dump());
          c.*member = v.get<double>();
        } else {
          if (!v.is_number_integer())
            fail(source, "'" + key + "' must be an integer, got " + v.dump());
          if (std::is_unsigned_v<T> && v.is_number_integer() && !v.is_number_unsigned())
            fail(source, "'" + key + "' must be >= 0, got " + v.dump());
          const auto x = v.get<int64_t>();
          if (std::is_same_v<T, int> && (x < INT32_MIN || x > INT32_MAX))
            fail(source, "'" + key + "' is out of range: " + v.dump());
          c.*member = static_cast<T>(std::is_unsigned_v<T> ? v.get<uint64_t>() : x);
        }
      },
      f.member);
}

}  // namespace

void apply_config_json(const nlohmann::json& j, SlamConfig& config, const std::string& source) {
  if (!j.is_object()) fail(source, "expected a JSON object of parameters");
  for (auto it = j.begin(); it != j.end(); ++it) {
    const Field* f = find_field(it.key());
    if (!f) fail(source, "unknown parameter '" + it.key() + "' (known: " + known_names() + ")");
    set_from_json(*f, it.value(), config, source);
  }
}

nlohmann::json read_json_file(const std::string& path, const std::string& what, bool allow_comments) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) fail(path, "is a directory");
  std::ifstream in(path);
  if (!in) fail(path, "cannot open " + what + ": " + std::strerror(errno));
  try {
    return nlohmann::json::parse(in, nullptr, true, allow_comments);
  } catch (const nlohmann::json::exception& e) {  // parse_error, or out_of_range for 1e999
    fail(path, std::string("not valid JSON: ") + e.what());
  } catch (const std::ios_base::failure& e) {  // libstdc++'s filebuf throws on a read error
    fail(path, "cannot read " + what + ": " + e.code().message());
  }
}

void apply_config_file(const std::string& path, SlamConfig& config) {
  apply_config_json(read_json_file(path, "config file", /*allow_comments=*/true), config, path);
}

void apply_config_assignment(const std::string& assignment, SlamConfig& config) {
  const size_t eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    fail("--set", "expected key=value, got '" + assignment + "'");
  const std::string key = assignment.substr(0, eq), text = assignment.substr(eq + 1);
  nlohmann::json v;
  try {
    v = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception&) {  // parse_error, or out_of_range for 1e999
    fail("--set", "value of '" + key + "' is not a number: '" + text + "'");
  }
  nlohmann::json j;
  j[key] = v;
  apply_config_json(j, config, "--set");
}

nlohmann::json config_to_json(const SlamConfig& config) {
  nlohmann::json j = nlohmann::json::object();
  for (const Field& f : fields())
    std::visit([&](auto member) { j[f.name] = config.*member; }, f.member);
  return j;
}

std::string describe_config_fields() {
  const SlamConfig defaults;
  std::ostringstream os;
  for (const Field& f : fields()) {
    std::visit([&](auto member) { os << "  " << f.name << " = " << defaults.*member; }, f.member);
    os << "    # " << f.help;
    if (f.range) os << "; " << f.range->rule;
    os << "\n";
  }
  return os.str();
}

std::string config_fields_markdown() {
  const SlamConfig defaults;
  std::ostringstream os;
  os << "# Parameters\n\n"
     << "Every parameter of `rbpf-slam map` and `live`, as a config file's key or `--set name=value`\n"
     << "(defaults < `--preset` < config file < `--set` < flags). Generated from the table in\n"
     << "`src/core/slam_config.cpp` (`tests/app/config_fields_test.cpp` fails when this page differs\n"
     << "from it; `RBPF_WRITE_DOCS=1` makes that test write it). The defaults live in each module's\n"
     << "options struct; the gmapping column is what `--preset gmapping` sets (blank: left as it is).\n\n"
     << "| name | default | range | gmapping | meaning |\n|---|---|---|---|---|\n";
  for (const Field& f : fields()) {
    os << "| `" << f.name << "` | ";
    std::visit([&](auto member) { os << nlohmann::json(defaults.*member).dump(); }, f.member);
    os << " | " << (f.range ? f.range->rule : "any") << " | ";
    if (f.gmapping)
      std::visit(
          [&](auto member) {
            using T = std::decay_t<decltype(defaults.*member)>;
            os << nlohmann::json(static_cast<T>(*f.gmapping)).dump();
          },
          f.member);
    os << " | " << f.help << " |\n";
  }
  return os.str();
}

}  // namespace rbpf
