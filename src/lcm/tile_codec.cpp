#include "lcm/tile_codec.h"

#include <stdexcept>

#include <zlib.h>

namespace rbpf {

std::vector<uint8_t> compress_cells(const std::vector<int8_t>& cells) {
  uLongf size = compressBound(static_cast<uLong>(cells.size()));
  std::vector<uint8_t> out(size);
  // Level 6: on map tiles (long runs of unknown and free) nearly as small as 9, and faster.
  if (compress2(out.data(), &size, reinterpret_cast<const Bytef*>(cells.data()),
                static_cast<uLong>(cells.size()), 6) != Z_OK)
    throw std::runtime_error("zlib: cannot compress a map tile");
  out.resize(size);
  return out;
}

bool decompress_cells(const uint8_t* data, size_t size, size_t cell_count,
                      std::vector<int8_t>& cells, std::string& error) {
  cells.assign(cell_count + 1, 0);  // one spare byte: a longer stream is detected
  uLongf out_size = static_cast<uLongf>(cells.size());
  const int rc = uncompress(reinterpret_cast<Bytef*>(cells.data()), &out_size, data, static_cast<uLong>(size));
  if (rc == Z_BUF_ERROR && out_size == cells.size()) {
    error = "tile inflates to more than " + std::to_string(cell_count) + " cells";
    return false;
  }
  if (rc != Z_OK) {
    error = "corrupt or truncated zlib stream";
    return false;
  }
  if (out_size != cell_count) {
    error = "tile inflates to " + std::to_string(out_size) + " cells, expected " + std::to_string(cell_count);
    return false;
  }
  cells.resize(cell_count);
  return true;
}

}  // namespace rbpf
