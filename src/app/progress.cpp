#include "app/progress.h"

#include <unistd.h>

#include <cstdio>

namespace rbpf {

Progress::Progress(std::string label)
    : label_(std::move(label)),
      enabled_(isatty(STDERR_FILENO) == 1) {}

Progress::~Progress() { finish(); }

void Progress::update(double fraction, size_t scans, size_t updates) {
  if (!enabled_) return;
  const double elapsed = since_start_.seconds();
  if (drawn_ && elapsed - last_draw_s_ < 0.2) return;
  last_draw_s_ = elapsed;
  drawn_ = true;
  std::fprintf(stderr, "\r%s: %zu scans  %5.1f%%  %zu updates  %.1f updates/s   ", label_.c_str(),
               scans, 100.0 * fraction, updates, elapsed > 0 ? updates / elapsed : 0.0);
  std::fflush(stderr);
}

void Progress::finish() {
  if (enabled_ && drawn_) std::fprintf(stderr, "\n");
  drawn_ = false;
}

}  // namespace rbpf
