// Helpers shared by the fuzz targets (tests/fuzz/*_fuzz.cpp): a check that
// stops the run with a message, and a scratch file for the APIs that read a
// path rather than a buffer.
//
// A target reports a bug by crashing: an escaped exception, a sanitizer
// report or a failed FUZZ_CHECK (abort). libFuzzer then saves the input; the
// replay test (replay_main.cpp) fails on the same input in the ordinary build.
#pragma once

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

namespace rbpf::fuzz {

[[noreturn]] inline void check_failed(const char* cond, const std::string& detail, const char* file,
                                      int line) {
  std::fprintf(stderr, "%s:%d: FUZZ_CHECK(%s) failed: %s\n", file, line, cond, detail.c_str());
  std::abort();
}

// FUZZ_CHECK(condition, detail): detail is any std::string expression, only
// evaluated when the check fails.
#define FUZZ_CHECK(cond, detail)                                            \
  do {                                                                      \
    if (!(cond)) ::rbpf::fuzz::check_failed(#cond, (detail), __FILE__, __LINE__); \
  } while (0)

// A file under $TMPDIR (or /tmp) owned by this process, rewritten for every
// input and removed at exit. `name` ends the path, so an API that looks at the
// extension (".json") sees the one it expects.
class ScratchFile {
 public:
  explicit ScratchFile(const std::string& name) {
    const char* tmp = std::getenv("TMPDIR");
    dir_ = std::filesystem::path(tmp && *tmp ? tmp : "/tmp") /
           ("rbpf_fuzz_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir_);
    path_ = (dir_ / name).string();
  }
  ~ScratchFile() {
    std::error_code ec;
    std::filesystem::remove_all(dir_, ec);
  }
  ScratchFile(const ScratchFile&) = delete;
  ScratchFile& operator=(const ScratchFile&) = delete;

  // Replaces the file's content; aborts if it cannot (that is no finding).
  const std::string& write(std::string_view bytes) const {
    std::ofstream out(path_, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    out.close();
    if (!out) {
      std::fprintf(stderr, "cannot write scratch file %s\n", path_.c_str());
      std::abort();
    }
    return path_;
  }
  const std::string& path() const { return path_; }

 private:
  std::filesystem::path dir_;
  std::string path_;
};

// Whether every byte is printable ASCII (what error messages must be, so a
// binary log line cannot garble the terminal).
inline bool printable(std::string_view s) {
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c < 0x20 || c > 0x7e) return false;
  }
  return true;
}

}  // namespace rbpf::fuzz
