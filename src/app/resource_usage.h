// Process resource figures for reports.
#pragma once

#include <cstddef>

namespace rbpf {

// Peak resident set size of this process in bytes (Linux VmHWM), 0 if unknown.
size_t peak_rss_bytes();

}  // namespace rbpf
