// Internal helper of the io layer: writes a whole file in one go and turns
// any failure (open, short write, sync, close, rename) into
// std::runtime_error naming it.
//
// Atomic where PATH is a regular file or does not exist yet: the bytes go to
// PATH.tmp, which is flushed to the disk (fsync) and then renamed over PATH,
// and the directory is synced so the rename itself survives a power cut. A
// reader, or a folder after kill -9 or a power cut, sees the old file or the
// new one, never a truncated one; a failed write removes PATH.tmp and leaves
// PATH as it was. Anything else at PATH (a symlink, a device such as
// /dev/stdout, a FIFO) is written through in place, as asked: replacing it
// would be wrong.
#pragma once

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <string>

namespace rbpf::io_detail {

// fsync of the directory holding `path` (best effort: some filesystems refuse it).
inline void sync_parent_dir(const std::string& path) {
  std::filesystem::path dir = std::filesystem::path(path).parent_path();
  if (dir.empty()) dir = ".";
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

// Writes `bytes` to the open `f` and closes it; returns 0 or the errno of the
// first failure (a short write, the flush, the sync when `sync`, the close).
inline int write_and_close(std::FILE* f, const void* data, size_t bytes, bool sync) {
  const size_t written = bytes ? std::fwrite(data, 1, bytes, f) : 0;
  int err = written == bytes ? 0 : (errno ? errno : EIO);
  if (!err && std::fflush(f) != 0) err = errno;
  if (!err && sync && ::fsync(::fileno(f)) != 0) err = errno;
  if (std::fclose(f) != 0 && !err) err = errno;
  return err;
}

inline void write_whole_file(const std::string& path, const void* data, size_t bytes) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(path, ec);
  const bool in_place = fs::exists(st) && !fs::is_regular_file(st);
  const std::string target = in_place ? path : path + ".tmp";
  std::FILE* f = std::fopen(target.c_str(), "wb");
  if (!f) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
  int err = write_and_close(f, data, bytes, !in_place);
  if (!in_place) {
    if (!err && std::rename(target.c_str(), path.c_str()) != 0) err = errno;
    if (err) std::remove(target.c_str());
    else sync_parent_dir(path);
  }
  if (err) throw std::runtime_error("cannot write " + path + ": " + std::strerror(err));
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
