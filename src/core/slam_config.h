// SlamConfig: every parameter of the system, each owned by its module's
// options struct (which holds its default, the only copy) and named once
// (core/config_table.h: the name, help, range and preset of each).
//
// Only the pipeline and the app layer see SlamConfig; a module takes its own
// options (the bases below, themselves made of their parts' options; see
// ParticleFilterOptions for why bases). Sources override the defaults in one
// direction only: defaults <- preset <- config file <- board profile <-
// command line. validate() is called once, before the pipeline is built; the
// modules trust it afterwards.
#pragma once

#include <string>
#include <vector>

#include "core/backend/loop_closure_options.h"
#include "core/backend/path_refinement.h"
#include "core/filter/particle_filter_options.h"
#include "core/odometry/log_time_offset.h"

namespace rbpf {

struct SlamConfig : ParticleFilterOptions, LoopClosureOptions, PathRefinementOptions, LaserTimeOffsetOptions {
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

}  // namespace rbpf
