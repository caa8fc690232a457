// Internal helper of the io layer: reads a text file (plain or .gz) of rows of
// finite numbers, '#' comments and blank lines skipped. Errors are thrown as
// std::runtime_error("PATH:LINE: message").
#pragma once

#include <cmath>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "io/log/line_source.h"
#include "io/log/text_fields.h"

namespace rbpf::io_detail {

// Calls row(values) for every data line; `names` gives the expected columns.
template <size_t N, typename RowFn>
void read_number_table(const std::string& path, const char* const (&names)[N], const char* layout, RowFn row) {
  LineSource source(path);
  std::vector<std::string_view> fields;
  std::string line;
  double values[N];
  auto fail = [&](const std::string& message) {
    throw std::runtime_error(path + ":" + std::to_string(source.line_number()) + ": " + message);
  };
  while (source.next(line)) {
    split_fields(line, fields);
    if (fields.empty() || fields[0].front() == '#') continue;
    if (fields.size() != N)
      fail("expected " + std::to_string(N) + " fields (" + layout + "), got " + std::to_string(fields.size()));
    for (size_t i = 0; i < N; ++i) {
      const NumStatus st = parse_number(fields[i], values[i]);
      const char* problem = st != NumStatus::Ok ? describe(st) : !std::isfinite(values[i]) ? "is not finite" : nullptr;
      if (problem)
        fail("field " + std::to_string(i + 1) + " (" + names[i] + ") " + quote(fields[i]) + " " + problem);
    }
    row(static_cast<const double*>(values));
  }
  if (!source.error().empty()) throw std::runtime_error(source.error());
}

}  // namespace rbpf::io_detail
