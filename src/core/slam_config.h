// SlamConfig: every parameter of the system, each owned by its module's
// options struct (which holds its default, the only copy) and named once
// (config_fields() below: the name, help, range and preset of each).
//
// Only the pipeline and the app layer see SlamConfig; a module takes its own
// options (the bases below, themselves made of their parts' options; see
// ParticleFilterOptions for why bases). Sources override the defaults in one
// direction only: defaults <- preset <- config file <- board profile <-
// command line. validate() is called once, before the pipeline is built; the
// modules trust it afterwards.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "core/backend/loop_closure_options.h"
#include "core/backend/path_refinement.h"
#include "core/filter/particle_filter_options.h"
#include "core/odometry/log_time_offset.h"
#include "core/odometry/scan_tracker.h"

namespace rbpf {

struct SlamConfig : ParticleFilterOptions,
                    ScanTrackerOptions,
                    LoopClosureOptions,
                    PathRefinementOptions,
                    LaserTimeOffsetOptions {
  // Returns one message per bad value ("particles must be in [1, 100000], got 0"); empty if valid.
  std::vector<std::string> validate() const;
};

// Names of the presets apply_preset() knows: "gmapping".
std::vector<std::string> preset_names();
// Sets the fields a preset fixes (the table's preset column) and leaves the
// rest. "gmapping": GMapping's ROS defaults for every parameter it has (the
// motion noise, matcher, likelihood, update policy, resampling and map cell),
// and no loop closure, guard or refinement: the filter as GMapping runs it,
// for comparisons one flag away. Throws std::invalid_argument naming the known
// presets for another name.
void apply_preset(const std::string& name, SlamConfig& config);

// The table of SlamConfig's parameters: for each its name (the member's name,
// which is also the key of a config file and of --set), what it means, the
// values it may take and the value the "gmapping" preset gives it. The one
// place a parameter is named outside its options struct: validate(),
// apply_preset(), the JSON readers and writers (app/options/config_fields.h), the
// summary's config block and the parameter list of docs/design/parameters.md
// are all driven by it (in slam_config.cpp).

using ConfigMember =
    std::variant<bool SlamConfig::*, int SlamConfig::*, double SlamConfig::*, uint64_t SlamConfig::*>;

// The values a parameter may take: lo..hi, either end open or closed; NaN is
// never inside, nor is an infinity unless an end is one.
struct ConfigRange {
  double lo, hi;
  bool lo_open, hi_open;
  const char* rule;  // as validate() words it: "in (0, 1000] m"
  bool contains(double v) const;
};

struct ConfigField {
  const char* name;
  ConfigMember member;
  const char* help;
  std::optional<ConfigRange> range;  // none: every value of the type
  std::optional<double> gmapping;    // the "gmapping" preset's value; none: left as it is
};

// Every parameter, in the order the documentation lists them.
const std::vector<ConfigField>& config_fields();
// The field called `name`, or nullptr.
const ConfigField* find_config_field(const std::string& name);
// The field's value in `config`, as a double (a bool is 0 or 1).
double config_value(const ConfigField& field, const SlamConfig& config);

}  // namespace rbpf
