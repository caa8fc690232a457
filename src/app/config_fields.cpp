#include "app/config_fields.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <variant>
#include <vector>

namespace rbpf {
namespace {

using Member = std::variant<bool SlamConfig::*, int SlamConfig::*, double SlamConfig::*,
                            uint64_t SlamConfig::*>;

struct Field {
  const char* name;
  Member member;
  const char* help;
};

const std::vector<Field>& fields() {
  static const std::vector<Field> table = {
      {"particles", &SlamConfig::particles, "number of particles N"},
      {"threads", &SlamConfig::threads, "worker threads, 0 = all cores"},
      {"seed", &SlamConfig::seed, "run seed for every random draw"},
      {"memory_budget_bytes", &SlamConfig::memory_budget_bytes, "cap particles to fit, 0 = none"},
      {"max_range_m", &SlamConfig::max_range_m, "readings >= this are no-return [m]"},
      {"usable_range_m", &SlamConfig::usable_range_m, "readings beyond are not matched [m]"},
      {"no_return_free_range_m", &SlamConfig::no_return_free_range_m, "no-returns clear free space up to [m], 0: never"},
      {"min_range_m", &SlamConfig::min_range_m, "readings <= this are invalid [m]"},
      {"linear_update_m", &SlamConfig::linear_update_m, "update after this much travel [m]"},
      {"angular_update_rad", &SlamConfig::angular_update_rad, "update after this much turn [rad]"},
      {"temporal_update_s", &SlamConfig::temporal_update_s, "update after this time, < 0 off [s]"},
      {"max_odometry_jump_m", &SlamConfig::max_odometry_jump_m, "larger steps are discontinuities [m]"},
      {"srr", &SlamConfig::srr, "odometry: translation noise from translation"},
      {"srt", &SlamConfig::srt, "odometry: rotation noise from translation"},
      {"str", &SlamConfig::str, "odometry: translation noise from rotation"},
      {"stt", &SlamConfig::stt, "odometry: rotation noise from rotation"},
      {"sample_every_scan", &SlamConfig::sample_every_scan, "motion noise per scan, else per update"},
      {"sigma", &SlamConfig::sigma, "scan score: exp(-d^2/sigma) [m^2]"},
      {"kernel_size", &SlamConfig::kernel_size, "endpoint search window [cells]"},
      {"lstep_m", &SlamConfig::lstep_m, "matcher initial linear step [m]"},
      {"astep_rad", &SlamConfig::astep_rad, "matcher initial angular step [rad]"},
      {"iterations", &SlamConfig::iterations, "matcher step halvings"},
      {"lsigma", &SlamConfig::lsigma, "likelihood: -d^2/lsigma per beam [m^2]"},
      {"ogain", &SlamConfig::ogain, "likelihood smoothing gain"},
      {"lskip", &SlamConfig::lskip, "match every (lskip+1)-th beam"},
      {"minimum_score", &SlamConfig::minimum_score, "keep odometry below this score"},
      {"free_cell_check", &SlamConfig::free_cell_check, "match cells with free space in front"},
      {"match_from_odometry", &SlamConfig::match_from_odometry, "also climb from the noise-free odometry prediction"},
      {"improved_proposal", &SlamConfig::improved_proposal, "draw poses from N(mu, Sigma) fitted around the match"},
      {"llsamplerange", &SlamConfig::llsamplerange, "proposal: +- linear sampling range [m]"},
      {"llsamplestep", &SlamConfig::llsamplestep, "proposal: linear sampling step [m]"},
      {"lasamplerange", &SlamConfig::lasamplerange, "proposal: +- angular sampling range [rad]"},
      {"lasamplestep", &SlamConfig::lasamplestep, "proposal: angular sampling step [rad]"},
      {"resample_threshold", &SlamConfig::resample_threshold, "resample when Neff < this * N"},
      {"delta_m", &SlamConfig::delta_m, "map cell size [m]"},
      {"occupied_threshold", &SlamConfig::occupied_threshold, "output map occupied above [0-1]"},
      {"tracking_guard", &SlamConfig::tracking_guard, "local guard: correlative search where the climb is lost"},
      {"guard_score_ratio", &SlamConfig::guard_score_ratio, "guard: search below this x the typical score [0-1]"},
      {"guard_turn_rate_rad_s", &SlamConfig::guard_turn_rate_rad_s, "guard: search after odometry turns this fast [rad/s], 0: off"},
      {"guard_linear_m", &SlamConfig::guard_linear_m, "guard: +- search window in x and y [m]"},
      {"guard_angular_rad", &SlamConfig::guard_angular_rad, "guard: +- search window in theta [rad]"},
      {"guard_max_range_m", &SlamConfig::guard_max_range_m, "guard: scan points searched up to [m]"},
      {"guard_min_gain", &SlamConfig::guard_min_gain, "guard: taken when it beats the climb by this share"},
      {"loop_closure", &SlamConfig::loop_closure, "search loop closures and optimise the best path"},
      {"loop_min_travel_m", &SlamConfig::loop_min_travel_m, "closures reach back at least this travel [m]"},
      {"loop_window_base_m", &SlamConfig::loop_window_base_m, "closure search half-width at zero travel [m]"},
      {"loop_window_per_m", &SlamConfig::loop_window_per_m, "closure search half-width per metre since [m/m]"},
      {"loop_max_window_m", &SlamConfig::loop_max_window_m, "closure search half-width at most [m]"},
      {"loop_angle_base_rad", &SlamConfig::loop_angle_base_rad, "closure angular window at zero travel [rad]"},
      {"loop_angle_per_m", &SlamConfig::loop_angle_per_m, "closure angular window per metre since [rad/m]"},
      {"loop_max_angle_rad", &SlamConfig::loop_max_angle_rad, "closure angular window at most [rad]"},
      {"loop_query_travel_m", &SlamConfig::loop_query_travel_m, "closure query: scans of the last [m]"},
      {"loop_search_every_m", &SlamConfig::loop_search_every_m, "travel between closure searches [m]"},
      {"loop_max_reference_nodes", &SlamConfig::loop_max_reference_nodes, "closure reference: nearest nodes"},
      {"loop_resolution_m", &SlamConfig::loop_resolution_m, "closure search grid cell [m]"},
      {"loop_blur_m", &SlamConfig::loop_blur_m, "closure grid blur sigma [m]"},
      {"loop_min_score", &SlamConfig::loop_min_score, "closure: lowest score accepted [0-1]"},
      {"loop_uniqueness_ratio", &SlamConfig::loop_uniqueness_ratio, "closure: a rival within this ratio is ambiguous"},
      {"loop_exclusion_m", &SlamConfig::loop_exclusion_m, "closure: rivals lie farther than this [m]"},
      {"loop_max_evaluations", &SlamConfig::loop_max_evaluations, "closure search: point lookups at most"},
      {"loop_sigma_m", &SlamConfig::loop_sigma_m, "closure edge std, translation [m]"},
      {"loop_sigma_rad", &SlamConfig::loop_sigma_rad, "closure edge std, rotation [rad]"},
      {"loop_max_residual", &SlamConfig::loop_max_residual, "drop a closure whose optimised error exceeds [sigma]"},
      {"chain_sigma_m", &SlamConfig::chain_sigma_m, "graph: update-to-update std floor [m]"},
      {"chain_sigma_per_m", &SlamConfig::chain_sigma_per_m, "graph: update-to-update std per metre [m/m]"},
      {"chain_sigma_rad", &SlamConfig::chain_sigma_rad, "graph: update-to-update std floor [rad]"},
      {"chain_sigma_rad_per_m", &SlamConfig::chain_sigma_rad_per_m, "graph: update-to-update std per metre [rad/m]"},
      {"loop_min_correction_m", &SlamConfig::loop_min_correction_m, "rebuild the map when the pose moves more [m]"},
      {"loop_min_correction_rad", &SlamConfig::loop_min_correction_rad, "or turns more [rad]"},
      {"loop_confirm_m", &SlamConfig::loop_confirm_m, "a larger correction needs the next search within [m]"},
      {"loop_confirm_rad", &SlamConfig::loop_confirm_rad, "and within [rad]"},
      {"refine_rounds", &SlamConfig::refine_rounds, "end of run: rounds of matching each update's scan on the finished map (0: off)"},
  };
  return table;
}

const Field* find_field(const std::string& name) {
  for (const Field& f : fields())
    if (name == f.name) return &f;
  return nullptr;
}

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
    os << "    # " << f.help << "\n";
  }
  return os.str();
}

}  // namespace rbpf
