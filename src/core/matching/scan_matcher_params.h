// ScanMatcherParams: the scan matcher's parameters (GMapping's names in
// SlamConfig), the only copy of their defaults; SlamConfig takes its own from
// here. A header of its own so that slam_config.h can include it.
#pragma once

namespace rbpf {

struct ScanMatcherParams {
  double sigma = 0.05;
  double lsigma = 0.075;
  int kernel_size = 1;
  double lstep_m = 0.05;
  double astep_rad = 0.05;
  int iterations = 5;
  bool free_cell_check = false;
};

}  // namespace rbpf
