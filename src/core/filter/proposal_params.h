// ProposalParams: the sampling grid of the improved proposal (core/filter/proposal.h),
// the only copy of its defaults; SlamConfig takes its own from here.
#pragma once

namespace rbpf {

struct ProposalParams {
  double linear_range_m = 0.01;   // GMapping llsamplerange
  double linear_step_m = 0.01;    // llsamplestep
  double angular_range_rad = 0.005;  // lasamplerange
  double angular_step_rad = 0.005;   // lasamplestep
};

}  // namespace rbpf
