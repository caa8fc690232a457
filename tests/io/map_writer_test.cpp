// Map files: PGM pixels and orientation, the ROS YAML text, and a PNG that a
// decoder built from zlib (CRC check + inflate) reads back to the same pixels.
#include "io/map_writer.h"
#include "io/png_writer.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "io_test_util.h"

namespace rbpf {
namespace {

using test::TempDir;

uint32_t be32(const std::string& s, size_t at) {
  return (uint32_t(uint8_t(s[at])) << 24) | (uint32_t(uint8_t(s[at + 1])) << 16) |
         (uint32_t(uint8_t(s[at + 2])) << 8) | uint32_t(uint8_t(s[at + 3]));
}

struct DecodedPng {
  uint32_t width = 0, height = 0;
  uint8_t bit_depth = 0, color_type = 0, interlace = 0;
  std::vector<std::string> chunk_types;
  std::vector<uint8_t> pixels;  // rows top first, filter bytes removed
};

// Decodes the subset our writer produces; fails the test on any format error.
DecodedPng decode_png(const std::string& file) {
  DecodedPng png;
  const std::string s = test::read_bytes(file);
  EXPECT_EQ(s.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  std::string idat;
  size_t at = 8;
  while (at + 12 <= s.size()) {
    const uint32_t len = be32(s, at);
    const std::string type = s.substr(at + 4, 4);
    EXPECT_LE(at + 12 + len, s.size()) << "chunk " << type << " runs past the end";
    if (at + 12 + len > s.size()) return png;
    const uint32_t crc = be32(s, at + 8 + len);
    EXPECT_EQ(crc32(0, reinterpret_cast<const Bytef*>(s.data() + at + 4), len + 4), crc) << "CRC of " << type;
    png.chunk_types.push_back(type);
    const std::string data = s.substr(at + 8, len);
    if (type == "IHDR") {
      png.width = be32(data, 0);
      png.height = be32(data, 4);
      png.bit_depth = uint8_t(data[8]);
      png.color_type = uint8_t(data[9]);
      png.interlace = uint8_t(data[12]);
    } else if (type == "IDAT") {
      idat += data;
    }
    at += 12 + len;
  }
  EXPECT_EQ(at, s.size()) << "trailing bytes after the last chunk";
  std::vector<uint8_t> raw(size_t(png.width + 1) * png.height);
  uLongf raw_len = raw.size();
  EXPECT_EQ(uncompress(raw.data(), &raw_len, reinterpret_cast<const Bytef*>(idat.data()), idat.size()), Z_OK);
  EXPECT_EQ(raw_len, raw.size());
  for (uint32_t row = 0; row < png.height; ++row) {
    const uint8_t* r = raw.data() + size_t(row) * (png.width + 1);
    EXPECT_EQ(r[0], 0) << "filter type of row " << row;
    png.pixels.insert(png.pixels.end(), r + 1, r + 1 + png.width);
  }
  return png;
}

// 3 x 2 map. Row 0 (lowest y): unknown, free, occupied.
// Row 1: 19 (free, <= 19.6), 64 (between thresholds: unknown), 65 (occupied).
MapImage small_map() {
  MapImage m;
  m.width = 3;
  m.height = 2;
  m.resolution_m = 0.05;
  m.origin_x_m = -1.5;
  m.origin_y_m = 2.25;
  m.cells = {-1, 0, 100, 19, 64, 65};
  return m;
}

TEST(MapWriter, PgmPixelsTopRowIsHighestY) {
  TempDir dir;
  write_map(dir.path().string(), "m", small_map());
  const std::string pgm = test::read_bytes(dir.file("m.pgm"));
  const std::string header = "P5\n3 2\n255\n";
  ASSERT_EQ(pgm.substr(0, header.size()), header);
  const std::string pixels = pgm.substr(header.size());
  // Top row = MapImage row 1, then row 0.
  EXPECT_EQ(pixels, std::string("\xfe\xcd\x00\xcd\xfe\x00", 6));
}

TEST(MapWriter, YamlLikeMapServer) {
  TempDir dir;
  write_map(dir.path().string(), "m", small_map());
  EXPECT_EQ(test::read_bytes(dir.file("m.yaml")),
            "image: m.pgm\n"
            "resolution: 0.050000\n"
            "origin: [-1.500000, 2.250000, 0.000000]\n"
            "negate: 0\n"
            "occupied_thresh: 0.65\n"
            "free_thresh: 0.196\n");
}

TEST(MapWriter, ThresholdsComeFromTheOptions) {
  TempDir dir;
  MapWriteOptions opt;
  opt.occupied_thresh = 0.5;
  opt.free_thresh = 0.25;
  MapImage m = small_map();
  m.cells = {49, 50, 25, 26, 101, -100};
  write_map(dir.path().string(), "t", m, opt);
  const std::string pgm = test::read_bytes(dir.file("t.pgm"));
  // Row 1: 26 unknown, 101 occupied, -100 unknown; row 0: 49 unknown, 50 occupied, 25 free.
  EXPECT_EQ(pgm.substr(11), std::string("\xcd\x00\xcd\xcd\x00\xfe", 6));
  const std::string yaml = test::read_bytes(dir.file("t.yaml"));
  EXPECT_NE(yaml.find("occupied_thresh: 0.5\nfree_thresh: 0.25\n"), std::string::npos) << yaml;
}

TEST(MapWriter, PngHasTheSamePixels) {
  TempDir dir;
  write_map(dir.path().string(), "m", small_map());
  const DecodedPng png = decode_png(dir.file("m.png"));
  EXPECT_EQ(png.width, 3u);
  EXPECT_EQ(png.height, 2u);
  EXPECT_EQ(png.bit_depth, 8);
  EXPECT_EQ(png.color_type, 0);
  EXPECT_EQ(png.interlace, 0);
  EXPECT_EQ(png.pixels, (std::vector<uint8_t>{254, 205, 0, 205, 254, 0}));
  ASSERT_GE(png.chunk_types.size(), 3u);
  EXPECT_EQ(png.chunk_types.front(), "IHDR");
  EXPECT_EQ(png.chunk_types.back(), "IEND");
}

TEST(MapWriter, CreatesMissingDirectories) {
  TempDir dir;
  const std::string nested = (dir.path() / "a" / "b" / "c").string();
  write_map(nested, "map", small_map());
  EXPECT_TRUE(std::filesystem::exists(nested + "/map.pgm"));
  EXPECT_TRUE(std::filesystem::exists(nested + "/map.yaml"));
  EXPECT_TRUE(std::filesystem::exists(nested + "/map.png"));
}

TEST(MapWriter, Errors) {
  TempDir dir;
  const std::string file = dir.file("plain_file");
  test::write_bytes(file, "x");
  EXPECT_THROW(write_map(file + "/sub", "m", small_map()), std::runtime_error);  // parent is a file
  MapImage empty;
  EXPECT_THROW(write_map(dir.path().string(), "m", empty), std::invalid_argument);
  MapImage wrong = small_map();
  wrong.cells.pop_back();
  EXPECT_THROW(write_map(dir.path().string(), "m", wrong), std::invalid_argument);
  MapWriteOptions bad;
  bad.free_thresh = 0.7;
  EXPECT_THROW(write_map(dir.path().string(), "m", small_map(), bad), std::invalid_argument);
}

TEST(PngWriter, LargerImageRoundTrip) {
  TempDir dir;
  const int w = 333, h = 201;
  std::vector<uint8_t> pixels(size_t(w) * h);
  uint32_t state = 7;
  for (auto& p : pixels) {
    state = state * 1103515245u + 12345u;
    p = uint8_t(state >> 24);
  }
  const std::string path = dir.file("big.png");
  write_png_gray8(path, w, h, pixels.data());
  const DecodedPng png = decode_png(path);
  EXPECT_EQ(png.width, uint32_t(w));
  EXPECT_EQ(png.height, uint32_t(h));
  EXPECT_EQ(png.pixels, pixels);
}

TEST(PngWriter, OnePixelAndErrors) {
  TempDir dir;
  const uint8_t one = 42;
  write_png_gray8(dir.file("one.png"), 1, 1, &one);
  EXPECT_EQ(decode_png(dir.file("one.png")).pixels, std::vector<uint8_t>{42});
  EXPECT_THROW(write_png_gray8(dir.file("zero.png"), 0, 5, &one), std::invalid_argument);
  const std::string bad = dir.file("no/dir/x.png");
  try {
    write_png_gray8(bad, 1, 1, &one);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace rbpf
