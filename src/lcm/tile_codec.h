// zlib for map tiles: a tile's int8 cells in, a zlib stream out, and back.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace rbpf {

std::vector<uint8_t> compress_cells(const std::vector<int8_t>& cells);

// Inflates `data` into exactly `cell_count` cells. Returns false, with the
// reason in `error`, for a corrupt stream or one of another size.
bool decompress_cells(const uint8_t* data, size_t size, size_t cell_count,
                      std::vector<int8_t>& cells, std::string& error);

}  // namespace rbpf
