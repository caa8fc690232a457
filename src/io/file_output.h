// Internal helper of the io layer: writes a whole file in one go and turns
// any failure (open, short write, close) into std::runtime_error naming it.
#pragma once

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

namespace rbpf::io_detail {

inline void write_whole_file(const std::string& path, const void* data, size_t bytes) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (!f) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  const size_t written = bytes ? std::fwrite(data, 1, bytes, f) : 0;
  const int write_errno = errno;
  const bool closed = std::fclose(f) == 0;
  if (written != bytes) throw std::runtime_error("cannot write " + path + ": " + std::strerror(write_errno));
  if (!closed) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
}

inline void write_whole_file(const std::string& path, const std::string& text) {
  write_whole_file(path, text.data(), text.size());
}

// printf-style append for numbers (fmt must produce well under 64 characters
// for sane values; longer output is still written in full).
template <typename... Args>
void append_format(std::string& out, const char* fmt, Args... args) {
  char buf[128];
  const int len = std::snprintf(buf, sizeof buf, fmt, args...);
  if (len < 0) return;
  if (static_cast<size_t>(len) < sizeof buf) {
    out.append(buf, static_cast<size_t>(len));
    return;
  }
  std::string big(static_cast<size_t>(len) + 1, '\0');
  std::snprintf(big.data(), big.size(), fmt, args...);
  big.pop_back();
  out += big;
}

}  // namespace rbpf::io_detail
