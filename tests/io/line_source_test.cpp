// LineSource: plain and gzip input, terminators, long lines, progress, and
// truncated / corrupt gzip streams.
#include "io/log/line_source.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <vector>

#include "io_test_util.h"

namespace rbpf {
namespace {

using test::TempDir;

std::vector<std::string> read_all(LineSource& src) {
  std::vector<std::string> lines;
  std::string line;
  while (src.next(line)) lines.push_back(line);
  return lines;
}

// Deterministic text of `n` lines that does not compress to nothing.
std::string numbered_lines(size_t n, std::vector<std::string>* lines = nullptr) {
  std::string text;
  uint32_t state = 12345;
  for (size_t i = 0; i < n; ++i) {
    std::string line = "LINE " + std::to_string(i);
    for (int k = 0; k < 12; ++k) {
      state = state * 1664525u + 1013904223u;
      line += " " + std::to_string(state % 100000);
    }
    if (lines) lines->push_back(line);
    text += line + "\n";
  }
  return text;
}

TEST(LineSource, PlainLinesWithBothTerminators) {
  TempDir dir;
  const std::string path = dir.file("a.txt");
  test::write_bytes(path, "first\nsecond\r\n\nfourth\r\nlast without newline");
  LineSource src(path);
  EXPECT_EQ(src.path(), path);
  std::string line;
  ASSERT_TRUE(src.next(line));
  EXPECT_EQ(line, "first");
  EXPECT_EQ(src.line_number(), 1u);
  ASSERT_TRUE(src.next(line));
  EXPECT_EQ(line, "second");
  ASSERT_TRUE(src.next(line));
  EXPECT_EQ(line, "");
  ASSERT_TRUE(src.next(line));
  EXPECT_EQ(line, "fourth");
  ASSERT_TRUE(src.next(line));
  EXPECT_EQ(line, "last without newline");
  EXPECT_EQ(src.line_number(), 5u);
  EXPECT_FALSE(src.next(line));
  EXPECT_FALSE(src.next(line));  // stays at the end
  EXPECT_TRUE(src.error().empty());
  EXPECT_DOUBLE_EQ(src.progress(), 1.0);
}

TEST(LineSource, OnlyTheLastCarriageReturnIsATerminator) {
  TempDir dir;
  const std::string path = dir.file("cr.txt");
  test::write_bytes(path, "a\rb\r\r\n");
  LineSource src(path);
  EXPECT_EQ(read_all(src), (std::vector<std::string>{"a\rb\r"}));
}

TEST(LineSource, EmptyFile) {
  TempDir dir;
  const std::string path = dir.file("empty.txt");
  test::write_bytes(path, "");
  LineSource src(path);
  std::string line = "junk";
  EXPECT_FALSE(src.next(line));
  EXPECT_TRUE(line.empty());
  EXPECT_TRUE(src.error().empty());
  EXPECT_EQ(src.line_number(), 0u);
  EXPECT_DOUBLE_EQ(src.progress(), 1.0);
}

TEST(LineSource, LinesLongerThanTheReadBuffer) {
  TempDir dir;
  const std::string longer(3 * 1024 * 1024 + 17, 'x');  // spans several 256 KiB chunks
  const std::string text = "short\n" + longer + "\nend\n";
  for (const bool gz : {false, true}) {
    const std::string path = dir.file(gz ? "long.gz" : "long.txt");
    if (gz)
      test::write_gz(path, text);
    else
      test::write_bytes(path, text);
    LineSource src(path);
    const auto lines = read_all(src);
    ASSERT_EQ(lines.size(), 3u) << path;
    EXPECT_EQ(lines[0], "short");
    EXPECT_EQ(lines[1], longer);
    EXPECT_EQ(lines[2], "end");
    EXPECT_TRUE(src.error().empty()) << src.error();
  }
}

TEST(LineSource, GzipIsDetectedByContentNotName) {
  TempDir dir;
  std::vector<std::string> expected;
  const std::string text = numbered_lines(100, &expected);
  const std::string gz_named_txt = dir.file("log.txt");
  const std::string plain_named_gz = dir.file("log.gz");
  test::write_gz(gz_named_txt, text);
  test::write_bytes(plain_named_gz, text);
  ASSERT_EQ(test::read_bytes(gz_named_txt).substr(0, 2), "\x1f\x8b");
  LineSource a(gz_named_txt), b(plain_named_gz);
  EXPECT_EQ(read_all(a), expected);
  EXPECT_EQ(read_all(b), expected);
  EXPECT_TRUE(a.error().empty());
  EXPECT_TRUE(b.error().empty());
}

TEST(LineSource, ProgressFollowsTheFileBytes) {
  TempDir dir;
  const std::string text = numbered_lines(200000);  // ~14 MB plain, a few MB gzip
  for (const bool gz : {false, true}) {
    const std::string path = dir.file(gz ? "p.gz" : "p.txt");
    if (gz)
      test::write_gz(path, text);
    else
      test::write_bytes(path, text);
    LineSource src(path);
    EXPECT_LE(src.progress(), 0.01);
    std::string line;
    double last = 0.0, at_half = -1.0;
    size_t n = 0;
    while (src.next(line)) {
      const double p = src.progress();
      ASSERT_GE(p, last) << "progress went back at line " << n;
      ASSERT_LE(p, 1.0);
      last = p;
      if (++n == 100000) at_half = p;
    }
    EXPECT_EQ(n, 200000u);
    // Lines are of similar length, so half the lines is about half the bytes.
    EXPECT_NEAR(at_half, 0.5, 0.1) << path;
    EXPECT_DOUBLE_EQ(src.progress(), 1.0);
  }
}

TEST(LineSource, TruncatedGzipDeliversCompleteLinesThenReportsTheBreak) {
  TempDir dir;
  std::vector<std::string> expected;
  const std::string text = numbered_lines(50000, &expected);
  const std::string full = dir.file("full.gz");
  test::write_gz(full, text);
  const std::string bytes = test::read_bytes(full);
  for (const double keep : {0.9, 0.5, 0.02}) {
    const std::string cut = dir.file("cut.gz");
    test::write_bytes(cut, bytes.substr(0, static_cast<size_t>(bytes.size() * keep)));
    LineSource src(cut);
    const auto lines = read_all(src);
    ASSERT_LT(lines.size(), expected.size());
    EXPECT_GT(lines.size(), 0u);
    // Every line handed out is complete and correct; the torn one is not delivered.
    for (size_t i = 0; i < lines.size(); ++i) ASSERT_EQ(lines[i], expected[i]) << "line " << i + 1;
    EXPECT_EQ(src.error(), cut + ": gzip stream truncated after line " + std::to_string(lines.size()) +
                               " (unexpected end of file)");
    EXPECT_EQ(src.line_number(), lines.size());
    std::string line;
    EXPECT_FALSE(src.next(line));
  }
}

TEST(LineSource, GzipWithoutItsTrailerIsTruncated) {
  TempDir dir;
  const std::string full = dir.file("full.gz");
  test::write_gz(full, "one\ntwo\n");
  const std::string bytes = test::read_bytes(full);
  const std::string cut = dir.file("cut.gz");
  test::write_bytes(cut, bytes.substr(0, bytes.size() - 4));  // CRC kept, length lost
  LineSource src(cut);
  const auto lines = read_all(src);
  EXPECT_LE(lines.size(), 2u);
  EXPECT_NE(src.error().find("gzip stream truncated"), std::string::npos) << src.error();
}

TEST(LineSource, HeaderOnlyGzip) {
  TempDir dir;
  const std::string path = dir.file("hdr.gz");
  test::write_bytes(path, std::string("\x1f\x8b\x08\x00\x00\x00\x00\x00\x02\x03", 10));
  LineSource src(path);
  EXPECT_TRUE(read_all(src).empty());
  EXPECT_EQ(src.error(), path + ": gzip stream truncated after line 0 (unexpected end of file)");
}

TEST(LineSource, CorruptGzipEndsWithAnError) {
  TempDir dir;
  std::vector<std::string> expected;
  const std::string text = numbered_lines(20000, &expected);
  const std::string full = dir.file("full.gz");
  test::write_gz(full, text);
  std::string bytes = test::read_bytes(full);
  // Overwrite a stretch in the middle of the deflate data.
  for (size_t i = bytes.size() / 2; i < bytes.size() / 2 + 64; ++i) bytes[i] = static_cast<char>(0xff);
  const std::string bad = dir.file("bad.gz");
  test::write_bytes(bad, bytes);
  LineSource src(bad);
  const auto lines = read_all(src);
  EXPECT_LT(lines.size(), expected.size());
  EXPECT_EQ(src.error().rfind(bad + ": gzip stream corrupt after line ", 0), 0u) << src.error();
}

TEST(LineSource, BadCrcIsCorrupt) {
  TempDir dir;
  const std::string full = dir.file("full.gz");
  test::write_gz(full, "one\ntwo\n");
  std::string bytes = test::read_bytes(full);
  bytes[bytes.size() - 8] = static_cast<char>(bytes[bytes.size() - 8] ^ 0x01);  // first CRC byte
  const std::string bad = dir.file("crc.gz");
  test::write_bytes(bad, bytes);
  LineSource src(bad);
  read_all(src);
  EXPECT_NE(src.error().find("incorrect data check"), std::string::npos) << src.error();
}

TEST(LineSource, MissingFileThrows) {
  TempDir dir;
  const std::string path = dir.file("nope.clf");
  try {
    LineSource src(path);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), "cannot open " + path + ": No such file or directory");
  }
}

TEST(LineSource, DirectoryThrows) {
  TempDir dir;
  EXPECT_THROW(LineSource src(dir.path().string()), std::runtime_error);
}

}  // namespace
}  // namespace rbpf
