// Fuzz target: one `--set name=value` assignment (apply_config_assignment),
// then SlamConfig::validate().
//
// Bad input throws std::runtime_error naming "--set"; anything else escaping
// is a finding. When accepted, the name before the first '=' is a parameter
// (config_to_json lists it) and every other parameter kept its default.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "app/options/config_fields.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string assignment(reinterpret_cast<const char*>(data), size);
  rbpf::SlamConfig config;
  try {
    rbpf::apply_config_assignment(assignment, config);
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    FUZZ_CHECK(what.rfind("--set: ", 0) == 0, what);
    return 0;
  }
  (void)config.validate();
  const std::string key = assignment.substr(0, assignment.find('='));
  const nlohmann::json now = rbpf::config_to_json(config);
  const nlohmann::json defaults = rbpf::config_to_json(rbpf::SlamConfig{});
  FUZZ_CHECK(now.contains(key), "accepted unknown name '" + key + "'");
  for (auto it = now.begin(); it != now.end(); ++it)
    FUZZ_CHECK(it.key() == key || it.value() == defaults.at(it.key()), "'" + key + "' also changed " + it.key());
  return 0;
}
