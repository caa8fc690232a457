#include "lcm/tile_codec.h"

#include <gtest/gtest.h>

namespace rbpf {
namespace {

TEST(TileCodecTest, RoundTrips) {
  std::vector<int8_t> cells(64 * 64, -1);
  for (size_t i = 0; i < cells.size(); i += 7) cells[i] = static_cast<int8_t>(i % 101);
  const std::vector<uint8_t> z = compress_cells(cells);
  EXPECT_LT(z.size(), cells.size());
  std::vector<int8_t> back;
  std::string error;
  ASSERT_TRUE(decompress_cells(z.data(), z.size(), cells.size(), back, error)) << error;
  EXPECT_EQ(back, cells);
}

TEST(TileCodecTest, RefusesCorruptTruncatedAndMisSizedStreams) {
  const std::vector<int8_t> cells(100, 0);
  std::vector<uint8_t> z = compress_cells(cells);
  std::vector<int8_t> out;
  std::string error;
  EXPECT_FALSE(decompress_cells(z.data(), z.size() / 2, cells.size(), out, error));
  EXPECT_NE(error.find("truncated"), std::string::npos) << error;
  EXPECT_FALSE(decompress_cells(z.data(), z.size(), 98, out, error));
  EXPECT_NE(error.find("more than 98"), std::string::npos) << error;
  EXPECT_FALSE(decompress_cells(z.data(), z.size(), 99, out, error));
  EXPECT_NE(error.find("expected 99"), std::string::npos) << error;
  EXPECT_FALSE(decompress_cells(z.data(), z.size(), 101, out, error));
  EXPECT_NE(error.find("expected 101"), std::string::npos) << error;
  z[z.size() / 2] ^= 0xff;
  EXPECT_FALSE(decompress_cells(z.data(), z.size(), cells.size(), out, error));
  const uint8_t junk[4] = {1, 2, 3, 4};
  EXPECT_FALSE(decompress_cells(junk, sizeof junk, cells.size(), out, error));
}

}  // namespace
}  // namespace rbpf
