// The root of the source tree, for tests that read its files (board/*.json,
// ../shared/datasets): $RBPF_SOURCE_DIR, which rbpf_add_test sets on every
// ctest test. It comes through the environment rather than the compile
// command so that the compiler cache serves a clone anywhere. Without it the
// calling test fails and "." is returned.
#pragma once

#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

namespace rbpf::test {

inline std::string source_dir() {
  const char* dir = std::getenv("RBPF_SOURCE_DIR");
  if (dir == nullptr || *dir == '\0') {
    ADD_FAILURE() << "RBPF_SOURCE_DIR is not set (ctest sets it; running a test binary by hand, "
                     "set it to the source tree)";
    return ".";
  }
  return dir;
}

}  // namespace rbpf::test
