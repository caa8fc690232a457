#include "core/slam_config.h"

#include <cfloat>
#include <climits>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/common/pose.h"

namespace rbpf {
namespace {

// The ranges, by the ends they include. DBL_MAX as an end keeps the
// infinities out (a finite bound), as every parameter needs.
ConfigRange closed(double lo, double hi, const char* rule) { return {lo, hi, false, false, rule}; }
ConfigRange open_closed(double lo, double hi, const char* rule) { return {lo, hi, true, false, rule}; }
ConfigRange open(double lo, double hi, const char* rule) { return {lo, hi, true, true, rule}; }
ConfigRange at_least(double lo, const char* rule) { return closed(lo, DBL_MAX, rule); }
ConfigRange above(double lo, const char* rule) { return open_closed(lo, DBL_MAX, rule); }
ConfigRange finite(const char* rule) { return closed(-DBL_MAX, DBL_MAX, rule); }

// Upper bounds keep every pose and endpoint within what the grid indexes: a
// garbage reading just under a max range of 1e31 m, or motion noise of 1e9,
// puts cells 2^31 apart and allocates an index over the span.
constexpr double kMaxRange_m = 1000.0;

using S = SlamConfig;
constexpr std::nullopt_t kNone = std::nullopt;

}  // namespace

bool ConfigRange::contains(double v) const {
  if (std::isnan(v)) return false;
  const bool above_lo = lo_open ? v > lo : v >= lo;
  const bool below_hi = hi_open ? v < hi : v <= hi;
  return above_lo && below_hi;
}

const std::vector<ConfigField>& config_fields() {
  static const std::vector<ConfigField> table = {
      // --- particles and threads
      {"particles", &S::particles, "number of particles N", closed(1, 100000, "in [1, 100000]"), 30},
      {"threads", &S::threads, "worker threads, 0 = all cores", closed(0, 1024, "in [0, 1024] (0 = all cores)"), kNone},
      {"seed", &S::seed, "run seed for every random draw", kNone, kNone},
      {"memory_budget_bytes", &S::memory_budget_bytes, "cap particles to fit, 0 = none", kNone, kNone},
      // --- sensor (SensorOptions)
      {"max_range_m", &S::max_range_m, "readings >= this are no-return [m]",
       open_closed(0, kMaxRange_m, "in (0, 1000] m"), kNone},
      {"usable_range_m", &S::usable_range_m, "readings beyond are not matched [m]",
       open_closed(0, kMaxRange_m, "in (0, 1000] m"), kNone},
      {"no_return_free_range_m", &S::no_return_free_range_m, "no-returns clear free space up to [m], 0: never",
       closed(0, kMaxRange_m, "in [0, 1000] m (0: never)"), 0.0},
      {"min_range_m", &S::min_range_m, "readings <= this are invalid [m]", at_least(0, "a non-negative number"), kNone},
      {"lskip", &S::lskip, "match every (lskip+1)-th beam", closed(0, INT_MAX, ">= 0"), 0},
      // --- update policy
      {"linear_update_m", &S::linear_update_m, "update after this much travel [m]", at_least(0, ">= 0"), 1.0},
      {"angular_update_rad", &S::angular_update_rad, "update after this much turn [rad]", at_least(0, ">= 0"), 0.5},
      {"temporal_update_s", &S::temporal_update_s, "update after this time, < 0 off [s]",
       finite("finite (< 0 disables it)"), -1.0},
      {"max_odometry_jump_m", &S::max_odometry_jump_m, "larger steps are discontinuities [m]",
       open_closed(0, kMaxRange_m, "in (0, 1000] m"), kNone},
      // --- motion model (MotionNoise)
      {"srr", &S::srr, "odometry: translation noise from translation", closed(0, 10, "in [0, 10]"), 0.1},
      {"srt", &S::srt, "odometry: rotation noise from translation", closed(0, 10, "in [0, 10]"), 0.2},
      {"str", &S::str, "odometry: translation noise from rotation", closed(0, 10, "in [0, 10]"), 0.1},
      {"stt", &S::stt, "odometry: rotation noise from rotation", closed(0, 10, "in [0, 10]"), 0.2},
      {"sample_every_scan", &S::sample_every_scan, "motion noise per scan, else per update", kNone, 1},
      // --- scan matcher (ScanMatcherOptions) and weights
      {"sigma", &S::sigma, "scan score: exp(-d^2/sigma) [m^2]", above(0, "> 0"), 0.05},
      {"kernel_size", &S::kernel_size, "endpoint search window [cells]", closed(0, 10, "in [0, 10]"), 1},
      {"lstep_m", &S::lstep_m, "matcher initial linear step [m]", open_closed(0, 1, "in (0, 1] m"), 0.05},
      {"astep_rad", &S::astep_rad, "matcher initial angular step [rad]", open_closed(0, kPi, "in (0, pi]"), 0.05},
      {"iterations", &S::iterations, "matcher step halvings", closed(0, 50, "in [0, 50]"), 5},
      {"lsigma", &S::lsigma, "likelihood: -d^2/lsigma per beam [m^2]", above(0, "> 0"), 0.075},
      {"ogain", &S::ogain, "likelihood smoothing gain", above(0, "> 0"), 3.0},
      {"ogain_particles", &S::ogain_particles, "weights: w = exp(l / (ogain x this)); 0 = the current N",
       closed(0, 100000, "in [0, 100000]"), 0},
      {"minimum_score", &S::minimum_score, "keep odometry below this score", finite("finite"), 0.0},
      {"free_cell_check", &S::free_cell_check, "match cells with free space in front", kNone, 0},
      {"match_from_odometry", &S::match_from_odometry, "also climb from the noise-free odometry prediction", kNone, 0},
      // --- improved proposal (ProposalOptions)
      {"improved_proposal", &S::improved_proposal, "draw poses from N(mu, Sigma) fitted around the match", kNone, 0},
      {"llsamplerange", &S::llsamplerange, "proposal: +- linear sampling range [m]", at_least(0, ">= 0"), 0.01},
      {"llsamplestep", &S::llsamplestep, "proposal: linear sampling step [m]", open_closed(0, 1, "in (0, 1] m"), 0.01},
      {"lasamplerange", &S::lasamplerange, "proposal: +- angular sampling range [rad]", at_least(0, ">= 0"), 0.005},
      {"lasamplestep", &S::lasamplestep, "proposal: angular sampling step [rad]", open_closed(0, kPi, "in (0, pi]"),
       0.005},
      // --- resampling and map (MapOptions)
      {"resample_threshold", &S::resample_threshold, "resample when Neff < this * N", closed(0, 1, "in [0, 1]"), 0.5},
      {"delta_m", &S::delta_m, "map cell size [m]", closed(0.005, 1, "in [0.005, 1] m"), 0.05},
      {"occupied_threshold", &S::occupied_threshold, "output map occupied above [0-1]", open(0, 1, "in (0, 1)"), 0.25},
      // --- local guard (TrackingGuardOptions)
      {"tracking_guard", &S::tracking_guard, "local guard: correlative search where the climb is lost", kNone, 0},
      {"guard_score_ratio", &S::guard_score_ratio, "guard: search below this x the typical score [0-1]",
       closed(0, 1, "in [0, 1]"), kNone},
      {"guard_turn_rate_rad_s", &S::guard_turn_rate_rad_s, "guard: search after odometry turns this fast [rad/s], 0: off",
       at_least(0, ">= 0 (rad/s; 0: off)"), kNone},
      {"guard_linear_m", &S::guard_linear_m, "guard: +- search window in x and y [m]", closed(0, 5, "in [0, 5] m"), kNone},
      {"guard_angular_rad", &S::guard_angular_rad, "guard: +- search window in theta [rad]", closed(0, kPi, "in [0, pi]"),
       kNone},
      {"guard_max_range_m", &S::guard_max_range_m, "guard: scan points searched up to [m]", above(0, "> 0 m"), kNone},
      {"guard_min_gain", &S::guard_min_gain, "guard: taken when it beats the climb by this share",
       closed(0, 10, "in [0, 10]"), kNone},
      // --- per-scan tracker (ScanTrackerOptions)
      {"scan_tracker", &S::scan_tracker, "match every scan and give the filter the laser-corrected odometry", kNone, 0},
      {"tracker_corrects_odometry", &S::tracker_corrects_odometry,
       "tracker: correct moving wheel odometry too (off: only where the log has none)", kNone, 0},
      {"tracker_disagreement_m", &S::tracker_disagreement_m, "tracker: a correction above this disagrees [m]",
       above(0, "> 0 m"), kNone},
      {"tracker_disagreement_rad", &S::tracker_disagreement_rad, "tracker: a correction above this disagrees [rad]",
       above(0, "> 0 rad"), kNone},
      // --- loop closure (LoopClosureOptions)
      {"loop_closure", &S::loop_closure, "search loop closures and optimise the best path", kNone, 0},
      {"loop_min_travel_m", &S::loop_min_travel_m, "closures reach back at least this travel [m]",
       open_closed(0, 1e5, "in (0, 1e5] m"), kNone},
      {"loop_window_base_m", &S::loop_window_base_m, "closure search half-width at zero travel [m]", at_least(0, ">= 0"),
       kNone},
      {"loop_window_per_m", &S::loop_window_per_m, "closure search half-width per metre since [m/m]",
       closed(0, 1, "in [0, 1]"), kNone},
      {"loop_max_window_m", &S::loop_max_window_m, "closure search half-width at most [m]",
       closed(0, 100, "in [0, 100] m"), kNone},
      {"loop_angle_base_rad", &S::loop_angle_base_rad, "closure angular window at zero travel [rad]",
       at_least(0, ">= 0"), kNone},
      {"loop_angle_per_m", &S::loop_angle_per_m, "closure angular window per metre since [rad/m]", at_least(0, ">= 0"),
       kNone},
      {"loop_max_angle_rad", &S::loop_max_angle_rad, "closure angular window at most [rad]",
       closed(0, kPi, "in [0, pi]"), kNone},
      {"loop_query_travel_m", &S::loop_query_travel_m, "closure query: scans of the last [m]",
       closed(0, 1000, "in [0, 1000] m"), kNone},
      {"loop_search_every_m", &S::loop_search_every_m, "travel between closure searches [m]", at_least(0, ">= 0"),
       kNone},
      {"loop_max_reference_nodes", &S::loop_max_reference_nodes, "closure reference: nearest nodes",
       closed(1, 100000, "in [1, 100000]"), kNone},
      {"loop_resolution_m", &S::loop_resolution_m, "closure search grid cell [m]", closed(0.01, 1, "in [0.01, 1] m"),
       kNone},
      // Its upper bound, 10 x loop_resolution_m, is checked in validate().
      {"loop_blur_m", &S::loop_blur_m, "closure grid blur sigma [m]", above(0, "in (0, 10 x loop_resolution_m]"),
       kNone},
      {"loop_min_score", &S::loop_min_score, "closure: lowest score accepted [0-1]", open_closed(0, 1, "in (0, 1]"),
       kNone},
      {"loop_uniqueness_ratio", &S::loop_uniqueness_ratio, "closure: a rival within this ratio is ambiguous",
       open_closed(0, 1, "in (0, 1]"), kNone},
      {"loop_exclusion_m", &S::loop_exclusion_m, "closure: rivals lie farther than this [m]", at_least(0, ">= 0"), kNone},
      {"loop_max_evaluations", &S::loop_max_evaluations, "closure search: point lookups at most",
       closed(1, 1e12, "in [1, 1e12]"), kNone},
      {"loop_sigma_m", &S::loop_sigma_m, "closure edge std, translation [m]", open_closed(0, 100, "in (0, 100]"), kNone},
      {"loop_sigma_rad", &S::loop_sigma_rad, "closure edge std, rotation [rad]", open_closed(0, 100, "in (0, 100]"),
       kNone},
      {"loop_max_residual", &S::loop_max_residual, "drop a closure whose optimised error exceeds [sigma]",
       above(0, "> 0"), kNone},
      {"chain_sigma_m", &S::chain_sigma_m, "graph: update-to-update std floor [m]", open_closed(0, 100, "in (0, 100]"),
       kNone},
      {"chain_sigma_per_m", &S::chain_sigma_per_m, "graph: update-to-update std per metre [m/m]",
       closed(0, 100, "in [0, 100]"), kNone},
      {"chain_sigma_rad", &S::chain_sigma_rad, "graph: update-to-update std floor [rad]",
       open_closed(0, 100, "in (0, 100]"), kNone},
      {"chain_sigma_rad_per_m", &S::chain_sigma_rad_per_m, "graph: update-to-update std per metre [rad/m]",
       closed(0, 100, "in [0, 100]"), kNone},
      {"loop_min_correction_m", &S::loop_min_correction_m, "rebuild the map when the pose moves more [m]",
       closed(0, 100, "in [0, 100]"), kNone},
      {"loop_min_correction_rad", &S::loop_min_correction_rad, "or turns more [rad]", closed(0, 100, "in [0, 100]"),
       kNone},
      {"loop_confirm_m", &S::loop_confirm_m, "a larger correction needs the next search within [m]",
       closed(0, 100, "in [0, 100]"), kNone},
      {"loop_confirm_rad", &S::loop_confirm_rad, "and within [rad]", closed(0, 100, "in [0, 100]"), kNone},
      // --- path refinement (PathRefinementOptions)
      {"refine_rounds", &S::refine_rounds,
       "end of run: rounds of matching each update's scan on the finished map (0: off)",
       closed(0, 1000, "in [0, 1000]"), 0},
      // --- laser-odometry time offset of a log (LaserTimeOffsetOptions; `map`)
      {"laser_time_offset_s", &S::laser_time_offset_s,
       "map: each scan gets the log's odometry at its stamp + this [s]; non-zero: not estimated",
       closed(-10, 10, "in [-10, 10] s"), 0.0},
      {"laser_time_offset_fit", &S::laser_time_offset_fit,
       "map: estimate the offset from the log and apply it when clearly non-zero", kNone, 0},
  };
  return table;
}

const ConfigField* find_config_field(const std::string& name) {
  for (const ConfigField& f : config_fields())
    if (name == f.name) return &f;
  return nullptr;
}

double config_value(const ConfigField& field, const SlamConfig& config) {
  return std::visit([&](auto member) { return static_cast<double>(config.*member); }, field.member);
}

namespace {

template <typename T>
std::string message(const char* name, const char* rule, T value) {
  std::ostringstream os;
  os << name << " must be " << rule << ", got " << value;
  return os.str();
}

}  // namespace

std::vector<std::string> SlamConfig::validate() const {
  std::vector<std::string> e;
  for (const ConfigField& f : config_fields()) {
    if (!f.range || f.range->contains(config_value(f, *this))) continue;
    std::visit([&](auto member) { e.push_back(message(f.name, f.range->rule, this->*member)); }, f.member);
  }
  // The rules between parameters. Else no reading can be a hit: nothing would
  // ever be matched or mapped.
  if (!(min_range_m < max_range_m && min_range_m < usable_range_m))
    e.push_back(message("min_range_m", "below max_range_m and usable_range_m", min_range_m));
  if (!(llsamplerange / llsamplestep <= 10 && lasamplerange / lasamplestep <= 10))
    e.push_back(message("llsamplerange/llsamplestep and lasamplerange/lasamplestep", "<= 10 (samples per axis)",
                        llsamplerange / llsamplestep));
  if (std::isfinite(loop_blur_m) && loop_blur_m > 0.0 && !(loop_blur_m <= 10.0 * loop_resolution_m))
    e.push_back(message("loop_blur_m", "in (0, 10 x loop_resolution_m]", loop_blur_m));
  return e;
}

std::vector<std::string> preset_names() { return {"gmapping"}; }

void apply_preset(const std::string& name, SlamConfig& c) {
  if (name != "gmapping") throw std::invalid_argument("unknown preset '" + name + "' (known: gmapping)");
  for (const ConfigField& f : config_fields()) {
    if (!f.gmapping) continue;
    std::visit(
        [&](auto member) {
          using T = std::decay_t<decltype(c.*member)>;
          c.*member = static_cast<T>(*f.gmapping);
        },
        f.member);
  }
}

}  // namespace rbpf
