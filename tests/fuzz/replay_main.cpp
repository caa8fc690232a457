// Replays fuzz inputs without libFuzzer: the main() of every NAME_fuzz_replay
// test of the ordinary build (gcc, the ASan preset, the cross builds under
// qemu). Each argument is a file or a directory; every regular file in a
// directory (sorted, not recursive, dot-files skipped) is read and passed to
// LLVMFuzzerTestOneInput once. A directory that does not exist counts as
// empty (a target may have no regression inputs yet), but the whole run must
// replay at least one input. A finding aborts, exactly as under libFuzzer.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size);

namespace fs = std::filesystem;

namespace {

std::vector<uint8_t> read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  if (!in) {
    std::fprintf(stderr, "replay: cannot read %s\n", p.string().c_str());
    std::exit(2);
  }
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: %s FILE_OR_DIR...\n", argv[0]);
    return 2;
  }
  size_t total = 0;
  for (int a = 1; a < argc; ++a) {
    const fs::path arg = argv[a];
    std::error_code ec;
    std::vector<fs::path> files;
    if (fs::is_directory(arg, ec)) {
      for (const auto& e : fs::directory_iterator(arg, ec))
        if (e.is_regular_file() && e.path().filename().string().front() != '.') files.push_back(e.path());
      std::sort(files.begin(), files.end());
    } else if (fs::is_regular_file(arg, ec)) {
      files.push_back(arg);
    } else {
      std::printf("replay: %s does not exist, 0 inputs\n", arg.string().c_str());
      continue;
    }
    for (const fs::path& f : files) {
      const std::vector<uint8_t> bytes = read_file(f);
      std::printf("replay: %s (%zu bytes)\n", f.string().c_str(), bytes.size());
      std::fflush(stdout);  // the last name printed is the input that crashed
      // An empty vector's data() may be null; libFuzzer passes a valid pointer.
      static const uint8_t kEmpty = 0;
      LLVMFuzzerTestOneInput(bytes.empty() ? &kEmpty : bytes.data(), bytes.size());
    }
    std::printf("replay: %zu inputs from %s\n", files.size(), arg.string().c_str());
    total += files.size();
  }
  if (total == 0) {
    std::fprintf(stderr, "replay: no inputs found, nothing was tested\n");
    return 1;
  }
  std::printf("replay: %zu inputs, no finding\n", total);
  return 0;
}
