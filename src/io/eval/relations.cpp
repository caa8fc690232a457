// Relations files: "t1 t2 x y z roll pitch yaw" per line. Only the planar
// part (x, y, yaw) is kept; z, roll and pitch are read (they must be numbers)
// and written back as 0.
#include "io/eval/relations.h"

#include "io/file_output.h"
#include "io/log/number_table.h"

namespace rbpf {

std::vector<Relation> read_relations(const std::string& path) {
  static const char* const kNames[8] = {"t1", "t2", "x", "y", "z", "roll", "pitch", "yaw"};
  std::vector<Relation> relations;
  io_detail::read_number_table(path, kNames, "t1 t2 x y z roll pitch yaw", [&](const double* v) {
    relations.push_back({v[0], v[1], {v[2], v[3], normalize_angle(v[7])}});
  });
  return relations;
}

void write_relations(const std::string& path, const std::vector<Relation>& relations) {
  std::string text;
  text.reserve(relations.size() * 96);
  for (const Relation& r : relations)
    io_detail::append_format(text, "%.6f %.6f %.6f %.6f 0.000000 0.000000 0.000000 %.6f\n", r.t1_s, r.t2_s,
                             r.delta.x, r.delta.y, r.delta.theta);
  io_detail::write_whole_file(path, text);
}

}  // namespace rbpf
