// ProposalOptions: the improved proposal's switch and its sampling grid
// (core/filter/proposal.h) under GMapping's names, the only copy of their defaults.
#pragma once

namespace rbpf {

struct ProposalOptions {
  bool improved_proposal = false;  // draw poses from N(mu, Sigma) fitted around the match
  double llsamplerange = 0.01;     // +- linear sampling range [m]
  double llsamplestep = 0.01;      // linear sampling step [m]
  double lasamplerange = 0.005;    // +- angular sampling range [rad]
  double lasamplestep = 0.005;     // angular sampling step [rad]
};

}  // namespace rbpf
