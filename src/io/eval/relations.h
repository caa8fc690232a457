// Ground-truth relations files of Kümmerle et al. (2009):
// "t1 t2 x y z roll pitch yaw" per line, the true pose at t2 expressed in the
// robot frame at t1 (m, rad). In 2D, z, roll and pitch are 0.
#pragma once

#include <string>
#include <vector>

#include "core/common/pose.h"

namespace rbpf {

struct Relation {
  double t1_s = 0.0;
  double t2_s = 0.0;
  Pose2 delta;  // pose at t2 in the frame of t1
};

// Throws std::runtime_error("PATH:LINE: message") on a malformed line.
std::vector<Relation> read_relations(const std::string& path);
void write_relations(const std::string& path, const std::vector<Relation>& relations);

}  // namespace rbpf
