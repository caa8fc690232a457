#include "core/slam_config.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/common/pose.h"

namespace rbpf {
namespace {

template <typename T>
void require(std::vector<std::string>& errors, bool ok, const char* name, const char* rule,
             T value) {
  if (ok) return;
  std::ostringstream os;
  os << name << " must be " << rule << ", got " << value;
  errors.push_back(os.str());
}

bool finite_positive(double v) { return std::isfinite(v) && v > 0.0; }
bool finite_non_negative(double v) { return std::isfinite(v) && v >= 0.0; }
bool noise_coefficient(double v) { return finite_non_negative(v) && v <= 10.0; }

constexpr double kMaxRange_m = 1000.0;

}  // namespace

std::vector<std::string> SlamConfig::validate() const {
  std::vector<std::string> e;
  require(e, particles >= 1 && particles <= 100000, "particles", "in [1, 100000]", particles);
  require(e, threads >= 0 && threads <= 1024, "threads", "in [0, 1024] (0 = all cores)", threads);
  // Upper bounds keep every pose and endpoint within what the grid indexes:
  // a garbage reading just under a max range of 1e31 m, or motion noise of
  // 1e9, put cells 2^31 apart and allocated an index over the span.
  require(e, finite_positive(max_range_m) && max_range_m <= kMaxRange_m, "max_range_m",
          "in (0, 1000] m", max_range_m);
  require(e, finite_positive(usable_range_m) && usable_range_m <= kMaxRange_m, "usable_range_m",
          "in (0, 1000] m", usable_range_m);
  require(e, finite_non_negative(min_range_m), "min_range_m", "a non-negative number",
          min_range_m);
  // Else no reading can be a hit: nothing would ever be matched or mapped.
  require(e, finite_non_negative(no_return_free_range_m) && no_return_free_range_m <= kMaxRange_m,
          "no_return_free_range_m", "in [0, 1000] m (0: never)", no_return_free_range_m);
  require(e, min_range_m < max_range_m && min_range_m < usable_range_m, "min_range_m",
          "below max_range_m and usable_range_m", min_range_m);
  require(e, finite_non_negative(linear_update_m), "linear_update_m", ">= 0", linear_update_m);
  require(e, finite_non_negative(angular_update_rad), "angular_update_rad", ">= 0",
          angular_update_rad);
  require(e, std::isfinite(temporal_update_s), "temporal_update_s", "finite (< 0 disables it)",
          temporal_update_s);
  require(e, finite_positive(max_odometry_jump_m) && max_odometry_jump_m <= kMaxRange_m,
          "max_odometry_jump_m", "in (0, 1000] m", max_odometry_jump_m);
  require(e, noise_coefficient(srr), "srr", "in [0, 10]", srr);
  require(e, noise_coefficient(srt), "srt", "in [0, 10]", srt);
  require(e, noise_coefficient(str), "str", "in [0, 10]", str);
  require(e, noise_coefficient(stt), "stt", "in [0, 10]", stt);
  require(e, finite_positive(sigma), "sigma", "> 0", sigma);
  require(e, kernel_size >= 0 && kernel_size <= 10, "kernel_size", "in [0, 10]", kernel_size);
  require(e, finite_positive(lstep_m) && lstep_m <= 1.0, "lstep_m", "in (0, 1] m", lstep_m);
  require(e, finite_positive(astep_rad) && astep_rad <= kPi, "astep_rad", "in (0, pi]",
          astep_rad);
  require(e, iterations >= 0 && iterations <= 50, "iterations", "in [0, 50]", iterations);
  require(e, finite_positive(lsigma), "lsigma", "> 0", lsigma);
  require(e, finite_positive(ogain), "ogain", "> 0", ogain);
  require(e, lskip >= 0, "lskip", ">= 0", lskip);
  require(e, std::isfinite(minimum_score), "minimum_score", "finite", minimum_score);
  require(e, std::isfinite(resample_threshold) && resample_threshold >= 0.0 &&
                 resample_threshold <= 1.0,
          "resample_threshold", "in [0, 1]", resample_threshold);
  require(e, std::isfinite(delta_m) && delta_m >= 0.005 && delta_m <= 1.0, "delta_m",
          "in [0.005, 1] m", delta_m);
  require(e, std::isfinite(occupied_threshold) && occupied_threshold > 0.0 &&
                 occupied_threshold < 1.0,
          "occupied_threshold", "in (0, 1)", occupied_threshold);
  require(e, finite_non_negative(llsamplerange), "llsamplerange", ">= 0", llsamplerange);
  require(e, finite_positive(llsamplestep) && llsamplestep <= 1.0, "llsamplestep", "in (0, 1] m",
          llsamplestep);
  require(e, finite_non_negative(lasamplerange), "lasamplerange", ">= 0", lasamplerange);
  require(e, finite_positive(lasamplestep) && lasamplestep <= kPi, "lasamplestep", "in (0, pi]",
          lasamplestep);
  require(e, llsamplerange / llsamplestep <= 10 && lasamplerange / lasamplestep <= 10,
          "llsamplerange/llsamplestep and lasamplerange/lasamplestep", "<= 10 (samples per axis)",
          llsamplerange / llsamplestep);
  require(e, std::isfinite(guard_score_ratio) && guard_score_ratio >= 0.0 && guard_score_ratio <= 1.0,
          "guard_score_ratio", "in [0, 1]", guard_score_ratio);
  require(e, finite_non_negative(guard_turn_rate_rad_s), "guard_turn_rate_rad_s", ">= 0 (rad/s; 0: off)",
          guard_turn_rate_rad_s);
  require(e, finite_non_negative(guard_linear_m) && guard_linear_m <= 5.0, "guard_linear_m", "in [0, 5] m",
          guard_linear_m);
  require(e, finite_non_negative(guard_angular_rad) && guard_angular_rad <= kPi, "guard_angular_rad",
          "in [0, pi]", guard_angular_rad);
  require(e, finite_positive(guard_max_range_m), "guard_max_range_m", "> 0 m", guard_max_range_m);
  require(e, finite_non_negative(guard_min_gain) && guard_min_gain <= 10.0, "guard_min_gain", "in [0, 10]",
          guard_min_gain);
  require(e, finite_positive(loop_min_travel_m) && loop_min_travel_m <= 1e5, "loop_min_travel_m",
          "in (0, 1e5] m", loop_min_travel_m);
  require(e, finite_non_negative(loop_window_base_m), "loop_window_base_m", ">= 0", loop_window_base_m);
  require(e, finite_non_negative(loop_window_per_m) && loop_window_per_m <= 1.0, "loop_window_per_m",
          "in [0, 1]", loop_window_per_m);
  require(e, finite_non_negative(loop_max_window_m) && loop_max_window_m <= 100.0, "loop_max_window_m",
          "in [0, 100] m", loop_max_window_m);
  require(e, finite_non_negative(loop_angle_base_rad), "loop_angle_base_rad", ">= 0", loop_angle_base_rad);
  require(e, finite_non_negative(loop_angle_per_m), "loop_angle_per_m", ">= 0", loop_angle_per_m);
  require(e, finite_non_negative(loop_max_angle_rad) && loop_max_angle_rad <= kPi, "loop_max_angle_rad",
          "in [0, pi]", loop_max_angle_rad);
  require(e, finite_non_negative(loop_query_travel_m) && loop_query_travel_m <= 1000.0,
          "loop_query_travel_m", "in [0, 1000] m", loop_query_travel_m);
  require(e, finite_non_negative(loop_search_every_m), "loop_search_every_m", ">= 0", loop_search_every_m);
  require(e, loop_max_reference_nodes >= 1 && loop_max_reference_nodes <= 100000,
          "loop_max_reference_nodes", "in [1, 100000]", loop_max_reference_nodes);
  require(e, std::isfinite(loop_resolution_m) && loop_resolution_m >= 0.01 && loop_resolution_m <= 1.0,
          "loop_resolution_m", "in [0.01, 1] m", loop_resolution_m);
  require(e, finite_positive(loop_blur_m) && loop_blur_m <= 10.0 * loop_resolution_m, "loop_blur_m",
          "in (0, 10 x loop_resolution_m]", loop_blur_m);
  require(e, std::isfinite(loop_min_score) && loop_min_score > 0.0 && loop_min_score <= 1.0,
          "loop_min_score", "in (0, 1]", loop_min_score);
  require(e, std::isfinite(loop_uniqueness_ratio) && loop_uniqueness_ratio > 0.0 && loop_uniqueness_ratio <= 1.0,
          "loop_uniqueness_ratio", "in (0, 1]", loop_uniqueness_ratio);
  require(e, finite_non_negative(loop_exclusion_m), "loop_exclusion_m", ">= 0", loop_exclusion_m);
  require(e, loop_max_evaluations >= 1 && loop_max_evaluations <= 1'000'000'000'000ull,
          "loop_max_evaluations", "in [1, 1e12]", loop_max_evaluations);
  for (const auto& [name, v] : {std::pair{"loop_sigma_m", loop_sigma_m}, {"loop_sigma_rad", loop_sigma_rad},
                                {"chain_sigma_m", chain_sigma_m}, {"chain_sigma_rad", chain_sigma_rad}})
    require(e, finite_positive(v) && v <= 100.0, name, "in (0, 100]", v);
  for (const auto& [name, v] : {std::pair{"chain_sigma_per_m", chain_sigma_per_m},
                                {"chain_sigma_rad_per_m", chain_sigma_rad_per_m},
                                {"loop_min_correction_m", loop_min_correction_m},
                                {"loop_min_correction_rad", loop_min_correction_rad},
                                {"loop_confirm_m", loop_confirm_m}, {"loop_confirm_rad", loop_confirm_rad}})
    require(e, finite_non_negative(v) && v <= 100.0, name, "in [0, 100]", v);
  require(e, finite_positive(loop_max_residual), "loop_max_residual", "> 0", loop_max_residual);
  require(e, refine_rounds >= 0 && refine_rounds <= 1000, "refine_rounds", "in [0, 1000]", refine_rounds);
  return e;
}

std::vector<std::string> preset_names() { return {"gmapping"}; }

void apply_preset(const std::string& name, SlamConfig& c) {
  if (name != "gmapping") throw std::invalid_argument("unknown preset '" + name + "' (known: gmapping)");
  // slam_gmapping's parameters, as its ROS node sets them.
  c.particles = 30;
  c.linear_update_m = 1.0;
  c.angular_update_rad = 0.5;
  c.temporal_update_s = -1.0;
  c.srr = 0.1, c.srt = 0.2, c.str = 0.1, c.stt = 0.2;
  c.sample_every_scan = true;
  c.sigma = 0.05;
  c.kernel_size = 1;
  c.lstep_m = 0.05;
  c.astep_rad = 0.05;
  c.iterations = 5;
  c.lsigma = 0.075;
  c.ogain = 3.0;
  c.lskip = 0;
  c.minimum_score = 0.0;
  c.free_cell_check = false;
  c.match_from_odometry = false;
  c.improved_proposal = false;
  c.llsamplerange = 0.01, c.llsamplestep = 0.01, c.lasamplerange = 0.005, c.lasamplestep = 0.005;
  c.resample_threshold = 0.5;
  c.delta_m = 0.05;
  c.occupied_threshold = 0.25;
  c.no_return_free_range_m = 0.0;  // GMapping skips readings beyond its max range
  c.loop_closure = false;
  c.tracking_guard = false;
  c.refine_rounds = 0;
}

}  // namespace rbpf
