// Fuzz target: a board profile file (board/NAME.json, `--board FILE.json`)
// read by load_board_profile, then applied to a SlamConfig.
//
// Bad input throws std::runtime_error "FILE: ..."; anything else escaping is
// a finding. An accepted profile keeps the promises of parse_profile: cores
// >= 1, threads <= hardware_threads, a budget in (0, ram], 1 <= default <=
// max particles; and applying it gives a config that validate() accepts.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

#include "app/options/board_profile.h"
#include "core/slam_config.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const rbpf::fuzz::ScratchFile scratch("board.json");
  const std::string& path =
      scratch.write(std::string_view(reinterpret_cast<const char*>(data), size));
  rbpf::BoardProfile b;
  try {
    b = rbpf::load_board_profile(path, "");
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    FUZZ_CHECK(what.rfind(path + ": ", 0) == 0, "message does not name the file: " + what);
    return 0;
  }
  FUZZ_CHECK(b.cores >= 1 && b.hardware_threads >= b.cores, "cores");
  FUZZ_CHECK(b.threads >= 0 && b.threads <= b.hardware_threads, "threads");
  FUZZ_CHECK(b.memory_budget_bytes > 0 && b.memory_budget_bytes <= b.ram_bytes, "budget");
  FUZZ_CHECK(b.default_particles >= 1 && b.max_particles >= b.default_particles, "particles");
  rbpf::SlamConfig config;
  rbpf::apply_board_profile(b, config);
  const auto errors = config.validate();
  FUZZ_CHECK(errors.empty(), "accepted profile gives an invalid config: " + errors.front());
  (void)rbpf::describe_board_profile(b);
  return 0;
}
