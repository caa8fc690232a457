// Fuzz target: the whole reader path, CarmenReader (LineSource + zlib +
// parse_carmen_line + bookkeeping) over a file made from the input, plain or
// gzip, whole, truncated or with one byte changed.
//
// Input: a 4-byte header, then the log text (an input shorter than 4 bytes is
// all text, read as a plain file). The header is chosen so that hand-written
// seeds stay readable text ("0   " = plain, "1   " = gzip, ...):
//   byte 0, bits 0-1  container: 0 plain, 1 gzip, 2 gzip cut short,
//                     3 gzip with one byte XORed with byte 3 (0 -> 1)
//           bit 2     strict (the first malformed line throws CarmenError)
//           bit 3     pad: a comment line first, so the text starts a few
//                     bytes before LineSource's 256 KiB read boundary and
//                     its lines straddle it (slow: about 50x the others)
//   bytes 1-2         little-endian position: where gzip is cut or changed
//                     (in bytes 2..size-1 of the .gz), or with pad how far
//                     before the boundary the text starts (0..255)
//   byte 3            the XOR value for container 3
//
// The oracle is a model of the reader: split the text at '\n', drop one
// trailing '\r', keep a last line without '\n' unless empty, parse each line.
//  - whole file (plain without the gzip magic, gzip, or a changed gzip that
//    zlib still accepts): the same counts, scans, last odometry, and no
//    stream error (non-strict); strict throws at the first malformed line,
//    with "PATH:LINE: " of that line, and only then;
//  - gzip cut at byte 2..size-1: a stream error naming the file, the lines
//    delivered a prefix of the complete lines (a cut line is never
//    delivered), the scans a prefix of the model's;
//  - a changed gzip that zlib rejects: a stream error (or CarmenError), and
//    no model (what was inflated before the CRC failed may differ);
//  - always: counts add up to stats().lines, progress() in [0, 1] and never
//    going back, nothing but CarmenError thrown, and only when strict.
#include <zlib.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "carmen_compare.h"
#include "fuzz_util.h"
#include "io/log/carmen_reader.h"

namespace {

using rbpf::CarmenLineKind;
using rbpf::LaserScan;
using rbpf::OdometryRecord;
using rbpf::fuzz::same;

constexpr size_t kReadChunk = 256 * 1024;  // LineSource's kChunkBytes

struct Model {
  size_t lines = 0, complete_lines = 0, laser = 0, odometry = 0, ignored = 0, malformed = 0;
  size_t first_malformed = 0;  // 1-based line number, 0 if none
  std::vector<LaserScan> scans;
  std::vector<size_t> scan_line;  // line number of each scan
  OdometryRecord last_odometry;
};

Model model_of(std::string_view text) {
  Model m;
  size_t begin = 0;
  while (begin < text.size()) {
    const size_t nl = text.find('\n', begin);
    const bool complete = nl != std::string_view::npos;
    std::string_view line = text.substr(begin, complete ? nl - begin : std::string_view::npos);
    begin = complete ? nl + 1 : text.size();
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    ++m.lines;
    if (complete) ++m.complete_lines;
    LaserScan scan;
    OdometryRecord odom;
    switch (rbpf::parse_carmen_line(line, scan, odom).kind) {
      case CarmenLineKind::Laser:
        ++m.laser;
        m.scans.push_back(std::move(scan));
        m.scan_line.push_back(m.lines);
        break;
      case CarmenLineKind::Odometry:
        ++m.odometry;
        m.last_odometry = odom;
        break;
      case CarmenLineKind::Ignored:
        ++m.ignored;
        break;
      case CarmenLineKind::Malformed:
        ++m.malformed;
        if (m.first_malformed == 0) m.first_malformed = m.lines;
        break;
    }
  }
  return m;
}

std::string gzip(std::string_view text) {
  z_stream s{};
  if (deflateInit2(&s, 6, Z_DEFLATED, 15 + 16, 8, Z_DEFAULT_STRATEGY) != Z_OK) std::abort();
  std::string out(deflateBound(&s, text.size()) + 32, '\0');
  s.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(text.data()));
  s.avail_in = static_cast<uInt>(text.size());
  s.next_out = reinterpret_cast<Bytef*>(out.data());
  s.avail_out = static_cast<uInt>(out.size());
  if (deflate(&s, Z_FINISH) != Z_STREAM_END) std::abort();
  out.resize(s.total_out);
  deflateEnd(&s);
  return out;
}

struct Run {
  std::vector<LaserScan> scans;
  rbpf::CarmenReaderStats stats;
  OdometryRecord last_odometry;
  bool threw = false;
  std::string thrown;
};

Run read_all(const std::string& path, bool strict) {
  Run run;
  rbpf::CarmenReaderOptions options;
  options.strict = strict;
  size_t warnings = 0;
  options.on_warning = [&](const std::string& w) {
    ++warnings;
    FUZZ_CHECK(w.rfind(path + ":", 0) == 0, w);
  };
  rbpf::CarmenReader reader(path, options);
  double progress = reader.progress();
  FUZZ_CHECK(progress >= 0.0 && progress <= 1.0, std::to_string(progress));
  LaserScan scan;
  try {
    while (reader.next_scan(scan)) {
      run.scans.push_back(scan);
      const double p = reader.progress();
      FUZZ_CHECK(p >= progress && p <= 1.0, std::to_string(progress) + " -> " + std::to_string(p));
      progress = p;
    }
  } catch (const rbpf::CarmenError& e) {
    FUZZ_CHECK(strict, std::string("CarmenError without strict: ") + e.what());
    run.threw = true;
    run.thrown = e.what();
  }
  run.stats = reader.stats();
  run.last_odometry = reader.last_odometry();
  const auto& st = run.stats;
  FUZZ_CHECK(st.lines == st.laser_scans + st.odometry + st.ignored + st.malformed, "counts do not add up");
  FUZZ_CHECK(st.laser_scans == run.scans.size(), "laser_scans != scans delivered");
  FUZZ_CHECK(warnings == st.malformed, "one warning per malformed line");
  FUZZ_CHECK(st.stream_error.empty() || st.stream_error.rfind(path + ": ", 0) == 0, st.stream_error);
  return run;
}

// The run read the whole text.
void expect_whole(const Run& run, const Model& m, bool strict, const std::string& path) {
  const auto& st = run.stats;
  FUZZ_CHECK(st.stream_error.empty(), st.stream_error);
  if (strict && m.first_malformed != 0) {
    FUZZ_CHECK(run.threw, "strict run did not throw at line " + std::to_string(m.first_malformed));
    FUZZ_CHECK(st.lines == m.first_malformed, "threw after " + std::to_string(st.lines) + " lines");
    const std::string where = path + ":" + std::to_string(m.first_malformed) + ": ";
    FUZZ_CHECK(run.thrown.rfind(where, 0) == 0, run.thrown);
    FUZZ_CHECK(st.malformed == 1, "strict: malformed lines counted before the throw");
  } else {
    FUZZ_CHECK(!run.threw, run.thrown);
    FUZZ_CHECK(st.lines == m.lines && st.laser_scans == m.laser && st.odometry == m.odometry &&
                   st.ignored == m.ignored && st.malformed == m.malformed,
               "counts differ from the model: lines " + std::to_string(st.lines) + " vs " +
                   std::to_string(m.lines));
    FUZZ_CHECK(same(run.last_odometry, m.last_odometry), "last odometry differs");
  }
  for (size_t i = 0; i < run.scans.size(); ++i)
    FUZZ_CHECK(i < m.scans.size() && same(run.scans[i], m.scans[i]), "scan " + std::to_string(i) + " differs");
}

// The run read a prefix of the text and then reported a broken stream.
void expect_prefix(const Run& run, const Model& m, bool strict) {
  const auto& st = run.stats;
  FUZZ_CHECK(st.lines <= m.complete_lines, "a cut line was delivered: " + std::to_string(st.lines) +
                                               " lines of " + std::to_string(m.complete_lines) + " complete");
  FUZZ_CHECK(run.scans.size() <= m.scans.size(), "more scans than the text holds");
  for (size_t i = 0; i < run.scans.size(); ++i)
    FUZZ_CHECK(same(run.scans[i], m.scans[i]), "scan " + std::to_string(i) + " differs");
  if (run.threw) {
    FUZZ_CHECK(st.lines == m.first_malformed, "threw at line " + std::to_string(st.lines));
  } else {
    FUZZ_CHECK(!strict || m.first_malformed == 0 || m.first_malformed > st.lines,
               "strict run passed malformed line " + std::to_string(m.first_malformed));
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const rbpf::fuzz::ScratchFile scratch("log.clf");
  uint8_t mode = 0, xor_value = 1;
  size_t position = 0;
  std::string text;
  if (size >= 4) {
    mode = data[0];
    position = data[1] | (static_cast<size_t>(data[2]) << 8);
    xor_value = data[3] ? data[3] : 1;
    text.assign(reinterpret_cast<const char*>(data) + 4, size - 4);
  } else {
    text.assign(reinterpret_cast<const char*>(data), size);
  }
  const int container = mode & 3;
  const bool strict = (mode & 4) != 0;
  if (mode & 8) {
    // "#", spaces, '\n': pad bytes in all (spaces are the cheapest bytes for
    // the tokenizer, and this line is parsed twice per input).
    const size_t pad = kReadChunk - 1 - (position & 255);
    text = "#" + std::string(pad - 2, ' ') + "\n" + text;
  }
  const Model m = model_of(text);

  std::string file = container == 0 ? text : gzip(text);
  const size_t gz_size = file.size();
  bool cut = false;
  if (container == 2) {
    file.resize(2 + position % (gz_size - 2));  // a gzip file is > 2 bytes
    cut = true;
  } else if (container == 3) {
    file[2 + position % (gz_size - 2)] ^= static_cast<char>(xor_value);
  }
  const std::string& path = scratch.write(file);
  const Run run = read_all(path, strict);

  const bool gzip_magic = text.size() >= 2 && text[0] == '\x1f' && text[1] == '\x8b';
  if (container == 0) {
    if (!gzip_magic) expect_whole(run, m, strict, path);  // else zlib inflates it: no model
  } else if (cut) {
    if (!run.threw) FUZZ_CHECK(!run.stats.stream_error.empty(), "a truncated .gz read without error");
    expect_prefix(run, m, strict);
  } else if (container == 1 || run.stats.stream_error.empty()) {
    expect_whole(run, m, strict, path);  // CRC-32 catches any one changed byte of the text
  }
  // A changed gzip that zlib rejects: lines inflated before the check failed
  // may differ from the text (the CRC is at the end), so only the invariants
  // of read_all hold.
  return 0;
}
