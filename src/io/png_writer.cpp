// Minimal PNG encoder: signature, IHDR (8-bit grayscale, no interlace), one
// zlib stream of all rows (each prefixed by filter type 0, "None") split over
// IDAT chunks, IEND. Chunk CRCs and compression come from zlib.
#include "io/png_writer.h"

#include <zlib.h>

#include <algorithm>
#include <stdexcept>
#include <vector>

#include "io/file_output.h"

namespace rbpf {

// zlib's level for the IDAT stream: 6 takes a fraction of level 9's time for
// a few more bytes (docs/MAPS.md), which counts on a board saving every few
// seconds (--save-every). The pixels are the same at any level.
constexpr int kPngZlibLevel = 6;

namespace {

void put_u32(std::vector<uint8_t>& out, uint32_t v) {
  out.push_back(static_cast<uint8_t>(v >> 24));
  out.push_back(static_cast<uint8_t>(v >> 16));
  out.push_back(static_cast<uint8_t>(v >> 8));
  out.push_back(static_cast<uint8_t>(v));
}

// Appends length, type, data, and the CRC over type + data.
void put_chunk(std::vector<uint8_t>& out, const char type[4], const uint8_t* data, size_t size) {
  put_u32(out, static_cast<uint32_t>(size));
  const size_t type_at = out.size();
  out.insert(out.end(), type, type + 4);
  if (size) out.insert(out.end(), data, data + size);
  const uLong crc = crc32(0L, out.data() + type_at, static_cast<uInt>(size + 4));
  put_u32(out, static_cast<uint32_t>(crc));
}

}  // namespace

void write_png_gray8(const std::string& path, int width, int height, const uint8_t* pixels) {
  // PNG needs at least one pixel in each dimension.
  if (width <= 0 || height <= 0 || !pixels)
    throw std::invalid_argument("write_png_gray8: " + path + ": image must be at least 1x1, got " +
                                std::to_string(width) + "x" + std::to_string(height));
  const size_t w = static_cast<size_t>(width), h = static_cast<size_t>(height);

  std::vector<uint8_t> raw;
  raw.reserve((w + 1) * h);
  for (size_t row = 0; row < h; ++row) {
    raw.push_back(0);  // filter type None
    raw.insert(raw.end(), pixels + row * w, pixels + (row + 1) * w);
  }
  uLongf packed_size = compressBound(static_cast<uLong>(raw.size()));
  std::vector<uint8_t> packed(packed_size);
  if (compress2(packed.data(), &packed_size, raw.data(), static_cast<uLong>(raw.size()), kPngZlibLevel) != Z_OK)
    throw std::runtime_error("cannot write " + path + ": zlib compression failed");

  uint8_t ihdr[13];
  for (int i = 0; i < 4; ++i) {
    ihdr[i] = static_cast<uint8_t>(static_cast<uint32_t>(width) >> (24 - 8 * i));
    ihdr[4 + i] = static_cast<uint8_t>(static_cast<uint32_t>(height) >> (24 - 8 * i));
  }
  ihdr[8] = 8;   // bit depth
  ihdr[9] = 0;   // colour type: grayscale
  ihdr[10] = 0;  // compression: deflate
  ihdr[11] = 0;  // filter method 0
  ihdr[12] = 0;  // no interlace

  static const uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  std::vector<uint8_t> png(kSignature, kSignature + 8);
  png.reserve(8 + 25 + 12 + packed_size + 12);
  put_chunk(png, "IHDR", ihdr, sizeof ihdr);
  // Several IDAT chunks form one zlib stream; chunk lengths stay far below 2^31.
  constexpr size_t kIdatBytes = 1 << 20;
  for (size_t at = 0; at < packed_size; at += kIdatBytes)
    put_chunk(png, "IDAT", packed.data() + at, std::min(kIdatBytes, static_cast<size_t>(packed_size) - at));
  put_chunk(png, "IEND", nullptr, 0);
  io_detail::write_whole_file(path, png.data(), png.size());
}

}  // namespace rbpf
