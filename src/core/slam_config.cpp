#include "core/slam_config.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "core/config_table.h"

namespace rbpf {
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
