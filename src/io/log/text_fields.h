// Internal helpers of the io layer (not part of its interface): white-space
// splitting into string_views and strict whole-token number conversion.
//
// Numbers go through std::from_chars, which is locale-free, needs no
// terminating NUL and tells exactly where a number stops, so "1.2.3" or "12abc"
// is rejected rather than read as a prefix. "nan", "inf" are accepted (the
// caller decides whether they are allowed), hexadecimal is not.
#pragma once

#include <charconv>
#include <cstdio>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <vector>

namespace rbpf::io_detail {

inline bool is_space(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\v' || c == '\f';
}

// Splits `line` at runs of white space; `out` is cleared first.
inline void split_fields(std::string_view line, std::vector<std::string_view>& out) {
  out.clear();
  size_t i = 0;
  const size_t n = line.size();
  while (i < n) {
    while (i < n && is_space(line[i])) ++i;
    const size_t start = i;
    while (i < n && !is_space(line[i])) ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
}

enum class NumStatus { Ok, NotNumber, OutOfRange };

// Converts the whole token to T (floating point or integer); a single leading
// '+' is accepted as strtod would. `out` is unchanged unless Ok.
template <typename T>
NumStatus parse_number(std::string_view tok, T& out) {
  const char* first = tok.data();
  const char* last = tok.data() + tok.size();
  if (last - first > 1 && *first == '+' && first[1] != '-' && first[1] != '+') ++first;
  if (first == last) return NumStatus::NotNumber;
  T value{};
  std::from_chars_result r;
  if constexpr (std::is_floating_point_v<T>) {
    r = std::from_chars(first, last, value, std::chars_format::general);
  } else {
    r = std::from_chars(first, last, value);
  }
  if (r.ec == std::errc::result_out_of_range && r.ptr == last) return NumStatus::OutOfRange;
  if (r.ec != std::errc() || r.ptr != last) return NumStatus::NotNumber;
  out = value;
  return NumStatus::Ok;
}

inline const char* describe(NumStatus st) {
  return st == NumStatus::OutOfRange ? "is out of range" : "is not a number";
}

// A token as it appears in a message: quoted, cut at 40 characters, with
// non-printable bytes escaped so a binary line cannot garble the log.
inline std::string quote(std::string_view tok) {
  constexpr size_t kMax = 40;
  std::string q = "'";
  for (size_t i = 0; i < tok.size() && i < kMax; ++i) {
    const unsigned char c = static_cast<unsigned char>(tok[i]);
    if (c >= 0x20 && c < 0x7f) {
      q += static_cast<char>(c);
    } else {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", c);
      q += hex;
    }
  }
  if (tok.size() > kMax) q += "...";
  return q + "'";
}

}  // namespace rbpf::io_detail
