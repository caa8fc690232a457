#include "app/resource_usage.h"

#include <sys/resource.h>

#include <cstdio>
#include <cstring>

#ifdef __GLIBC__
#include <malloc.h>
#endif

namespace rbpf {

namespace {

// A "Vm...:   N kB" field of /proc/self/status in bytes, 0 if absent.
size_t status_field_bytes(const char* field) {
  size_t kb = 0;
  if (std::FILE* f = std::fopen("/proc/self/status", "r")) {
    char line[256];
    const size_t n = std::strlen(field);
    while (std::fgets(line, sizeof line, f))
      if (std::strncmp(line, field, n) == 0 && std::sscanf(line + n, "%zu", &kb) == 1) break;
    std::fclose(f);
  }
  return kb * 1024;
}

}  // namespace

size_t current_rss_bytes() { return status_field_bytes("VmRSS:"); }

size_t peak_rss_bytes() {
  if (const size_t b = status_field_bytes("VmHWM:")) return b;
  struct rusage u {};
  if (getrusage(RUSAGE_SELF, &u) == 0) return static_cast<size_t>(u.ru_maxrss) * 1024;
  return 0;
}

void release_free_memory() {
#ifdef __GLIBC__
  malloc_trim(0);
#endif
}

}  // namespace rbpf
