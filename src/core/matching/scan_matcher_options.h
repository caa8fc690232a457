// ScanMatcherOptions: the scan matcher's parameters under GMapping's names,
// the only copy of their defaults.
#pragma once

namespace rbpf {

struct ScanMatcherOptions {
  double sigma = 0.05;      // endpoint match: score += exp(-d^2 / sigma) [m^2]
  double lsigma = 0.075;    // beam likelihood: log p(z|x) += -d^2 / lsigma [m^2]
  int kernel_size = 1;      // search window around each endpoint [cells]
  double lstep_m = 0.05;    // initial linear step of the hill climber
  double astep_rad = 0.05;  // initial angular step
  int iterations = 5;       // step halvings
  bool free_cell_check = false;  // match only cells with free space in front (see ScanMatcher)
};

}  // namespace rbpf
