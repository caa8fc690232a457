// Fuzz target: parse_byte_size ("1GiB", "512MiB", "300MB", "1048576"), as
// used by --memory-budget and the board profiles' size strings.
//
// Bad input throws std::invalid_argument; anything else escaping is a
// finding. An accepted text holds no NUL byte (a NUL cannot be part of a
// size: reading up to it would take "1\0GiB" for 1 byte), and its value
// reads back the same from its decimal form.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "app/options/byte_size.h"
#include "fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  uint64_t bytes = 0;
  try {
    bytes = rbpf::parse_byte_size(text);
  } catch (const std::invalid_argument&) {
    return 0;
  }
  FUZZ_CHECK(text.find('\0') == std::string::npos, "accepted a size with a NUL byte: " + std::to_string(bytes));
  const std::string decimal = std::to_string(bytes);
  FUZZ_CHECK(rbpf::parse_byte_size(decimal) == bytes, decimal);
  return 0;
}
