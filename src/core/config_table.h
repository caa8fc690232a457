// The table of SlamConfig's parameters: for each its name (the member's name,
// which is also the key of a config file and of --set), what it means, the
// values it may take and the value the "gmapping" preset gives it. The one
// place a parameter is named outside its options struct: validate(),
// apply_preset(), the JSON readers and writers (app/options/config_fields.h), the
// summary's config block and the parameter list of docs/design/parameters.md
// are all driven by it.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "core/slam_config.h"

namespace rbpf {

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
