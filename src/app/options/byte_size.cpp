#include "app/options/byte_size.h"

#include <cmath>
#include <cstdlib>
#include <stdexcept>

namespace rbpf {

uint64_t parse_byte_size(const std::string& text) {
  // strtod stops at a NUL, which would read "1\0GiB" as 1 byte.
  if (text.find('\0') != std::string::npos)
    throw std::invalid_argument("'" + text + "' is not a memory size (it holds a NUL byte)");
  const char* begin = text.c_str();
  char* end = nullptr;
  const double value = std::strtod(begin, &end);
  if (end == begin || !std::isfinite(value) || value < 0)
    throw std::invalid_argument("'" + text + "' is not a memory size (e.g. 1GiB, 512MiB)");
  const std::string unit(end);
  double scale = 0;
  if (unit.empty() || unit == "B") scale = 1;
  else if (unit == "KiB") scale = 1024.0;
  else if (unit == "MiB") scale = 1024.0 * 1024;
  else if (unit == "GiB") scale = 1024.0 * 1024 * 1024;
  else if (unit == "kB" || unit == "KB") scale = 1e3;
  else if (unit == "MB") scale = 1e6;
  else if (unit == "GB") scale = 1e9;
  else
    throw std::invalid_argument("'" + text + "': unknown unit '" + unit +
                                "' (use B, KiB, MiB, GiB, kB, MB or GB)");
  const double bytes = value * scale;
  if (bytes > 1.8e19) throw std::invalid_argument("'" + text + "' is too large");
  // 0 means "no budget" to callers, so a non-zero size must not round to it.
  if (value > 0 && bytes < 1) throw std::invalid_argument("'" + text + "' is less than one byte");
  return static_cast<uint64_t>(bytes);
}

}  // namespace rbpf
