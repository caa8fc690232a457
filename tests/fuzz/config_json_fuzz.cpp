// Fuzz target: a JSON config file (`rbpf-slam map --config FILE`) applied to
// SlamConfig with apply_config_file, then SlamConfig::validate().
//
// The contract (src/app/options/config_fields.h): bad input throws std::runtime_error
// "SOURCE: ..." naming the file; anything else escaping (a json exception, a
// crash, a sanitizer report) is a finding. When the file is accepted, the
// config written back by config_to_json and applied to fresh defaults gives
// the same config (every key maps to one member and back), and validate()
// runs on it (its verdict is free: a config file may be out of range).
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

#include "app/options/config_fields.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const rbpf::fuzz::ScratchFile scratch("config.json");
  const std::string& path =
      scratch.write(std::string_view(reinterpret_cast<const char*>(data), size));
  rbpf::SlamConfig config;
  try {
    rbpf::apply_config_file(path, config);
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    FUZZ_CHECK(what.rfind(path + ": ", 0) == 0, "message does not name the file: " + what);
    return 0;
  }
  (void)config.validate();
  const nlohmann::json written = rbpf::config_to_json(config);
  rbpf::SlamConfig again;
  rbpf::apply_config_json(written, again, "round trip");
  FUZZ_CHECK(rbpf::config_to_json(again) == written, written.dump());
  return 0;
}
