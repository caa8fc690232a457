#include "app/resource_usage.h"

#include <sys/resource.h>

#include <cstdio>
#include <cstring>

#ifdef __GLIBC__
#include <malloc.h>
#endif

namespace rbpf {

size_t peak_rss_bytes() {
  if (std::FILE* f = std::fopen("/proc/self/status", "r")) {
    char line[256];
    size_t kb = 0;
    while (std::fgets(line, sizeof line, f))
      if (std::strncmp(line, "VmHWM:", 6) == 0 && std::sscanf(line + 6, "%zu", &kb) == 1) break;
    std::fclose(f);
    if (kb > 0) return kb * 1024;
  }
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
