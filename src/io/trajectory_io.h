// Trajectory files: one pose per line, "timestamp x y theta" (s, m, m, rad).
// Lines starting with '#' and blank lines are comments.
#pragma once

#include <string>
#include <vector>

#include "core/common/pose.h"

namespace rbpf {

// TimedPose is defined in core/common/pose.h.

// Throws std::runtime_error naming the path if it cannot be written.
void write_trajectory(const std::string& path, const std::vector<TimedPose>& poses);

// Throws std::runtime_error("PATH:LINE: message") on a malformed line.
std::vector<TimedPose> read_trajectory(const std::string& path);

}  // namespace rbpf
