// Trajectory files: "timestamp x y theta" per line, %.6f.
#include "io/trajectory_io.h"

#include "io/file_output.h"
#include "io/log/number_table.h"

namespace rbpf {

void write_trajectory(const std::string& path, const std::vector<TimedPose>& poses) {
  std::string text;
  text.reserve(poses.size() * 48);
  for (const TimedPose& p : poses)
    io_detail::append_format(text, "%.6f %.6f %.6f %.6f\n", p.timestamp_s, p.pose.x, p.pose.y, p.pose.theta);
  io_detail::write_whole_file(path, text);
}

std::vector<TimedPose> read_trajectory(const std::string& path) {
  static const char* const kNames[4] = {"timestamp", "x", "y", "theta"};
  std::vector<TimedPose> poses;
  io_detail::read_number_table(path, kNames, "timestamp x y theta", [&](const double* v) {
    poses.push_back({v[0], {v[1], v[2], normalize_angle(v[3])}});
  });
  return poses;
}

}  // namespace rbpf
