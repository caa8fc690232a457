// Process resource figures for reports.
#pragma once

#include <cstddef>

namespace rbpf {

// Peak resident set size of this process in bytes (Linux VmHWM), 0 if unknown.
size_t peak_rss_bytes();

// Resident set size of this process now, in bytes (Linux VmRSS), 0 if unknown.
size_t current_rss_bytes();

// Hands memory the allocator holds but no longer uses back to the system
// (glibc's malloc_trim; a no-op elsewhere). Called after the memory budget
// lowered the particle count, so the freed tiles leave the RSS too.
void release_free_memory();

}  // namespace rbpf
