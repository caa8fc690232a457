#include "lcm/map_tiler.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace rbpf {
namespace {

// floor(a / b) for b > 0.
int32_t floor_div(int32_t a, int32_t b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

}  // namespace

MapWindow window_of(const MapImage& map) {
  MapWindow w;
  w.resolution_m = map.resolution_m;
  // origin = (ix0 - 0.5) * resolution (see OccupancyGrid::to_image).
  w.cell_ix0 = static_cast<int32_t>(std::lround(map.origin_x_m / map.resolution_m + 0.5));
  w.cell_iy0 = static_cast<int32_t>(std::lround(map.origin_y_m / map.resolution_m + 0.5));
  w.width = map.width;
  w.height = map.height;
  w.origin_x_m = map.origin_x_m;
  w.origin_y_m = map.origin_y_m;
  return w;
}

bool MapTile::all_unknown() const {
  return std::all_of(cells.begin(), cells.end(), [](int8_t c) { return c < 0; });
}

MapTiler::MapTiler(int tile_size_cells) : tile_size_(tile_size_cells) {
  if (tile_size_cells <= 0) throw std::invalid_argument("MapTiler: tile size must be > 0");
}

std::vector<MapTile> MapTiler::tiles_of(const MapImage& map) const {
  std::vector<MapTile> out;
  if (map.width <= 0 || map.height <= 0) return out;
  const MapWindow w = window_of(map);
  const int32_t s = tile_size_;
  const int32_t tx0 = floor_div(w.cell_ix0, s), tx1 = floor_div(w.cell_ix0 + w.width - 1, s);
  const int32_t ty0 = floor_div(w.cell_iy0, s), ty1 = floor_div(w.cell_iy0 + w.height - 1, s);
  for (int32_t ty = ty0; ty <= ty1; ++ty) {
    for (int32_t tx = tx0; tx <= tx1; ++tx) {
      MapTile t{tx, ty, std::vector<int8_t>(static_cast<size_t>(s) * s, int8_t{-1})};
      // Rows and columns of the tile inside the window.
      const int32_t c0 = std::max(0, tx * s - w.cell_ix0), c1 = std::min(w.width, (tx + 1) * s - w.cell_ix0);
      const int32_t r0 = std::max(0, ty * s - w.cell_iy0), r1 = std::min(w.height, (ty + 1) * s - w.cell_iy0);
      for (int32_t r = r0; r < r1; ++r) {
        const int8_t* src = &map.cells[static_cast<size_t>(r) * map.width + c0];
        int8_t* dst = &t.cells[static_cast<size_t>(r + w.cell_iy0 - ty * s) * s + (c0 + w.cell_ix0 - tx * s)];
        std::copy(src, src + (c1 - c0), dst);
      }
      out.push_back(std::move(t));
    }
  }
  return out;
}

std::vector<MapTile> MapTiler::changed(const MapImage& map) {
  std::vector<MapTile> out;
  std::set<TileKey> seen;
  for (MapTile& t : tiles_of(map)) {
    seen.insert(t.key());
    auto it = sent_.find(t.key());
    const bool unknown = t.all_unknown();
    if (it == sent_.end()) {
      if (unknown) continue;  // the receiver has it as unknown already
      sent_.emplace(t.key(), t.cells);
    } else {
      if (it->second == t.cells) continue;
      if (unknown) sent_.erase(it);
      else it->second = t.cells;
    }
    out.push_back(std::move(t));
  }
  // Sent tiles the window no longer covers: unknown for the receiver too.
  for (auto it = sent_.begin(); it != sent_.end();) {
    if (seen.count(it->first)) {
      ++it;
      continue;
    }
    out.push_back({it->first.first, it->first.second,
                   std::vector<int8_t>(static_cast<size_t>(tile_size_) * tile_size_, int8_t{-1})});
    it = sent_.erase(it);
  }
  return out;
}

std::vector<MapTile> MapTiler::keyframe(const MapImage& map) {
  std::vector<MapTile> out;
  sent_.clear();
  for (MapTile& t : tiles_of(map)) {
    if (t.all_unknown()) continue;
    sent_.emplace(t.key(), t.cells);
    out.push_back(std::move(t));
  }
  return out;
}

void MapAssembler::apply(const MapTile& tile) {
  if (tile.cells.size() != static_cast<size_t>(tile_size_) * tile_size_)
    throw std::invalid_argument("MapAssembler: tile of the wrong size");
  if (tile.all_unknown()) tiles_.erase(tile.key());
  else tiles_[tile.key()] = tile.cells;
}

void MapAssembler::retain_only(const std::set<TileKey>& keep) {
  for (auto it = tiles_.begin(); it != tiles_.end();) it = keep.count(it->first) ? std::next(it) : tiles_.erase(it);
}

MapImage MapAssembler::image() const {
  MapImage m;
  m.width = window_.width;
  m.height = window_.height;
  m.resolution_m = window_.resolution_m;
  m.origin_x_m = window_.origin_x_m;
  m.origin_y_m = window_.origin_y_m;
  m.cells.assign(static_cast<size_t>(m.width) * m.height, int8_t{-1});
  const int32_t s = tile_size_;
  for (const auto& [key, cells] : tiles_) {
    for (int32_t r = 0; r < s; ++r) {
      const int32_t row = key.second * s + r - window_.cell_iy0;
      if (row < 0 || row >= m.height) continue;
      for (int32_t c = 0; c < s; ++c) {
        const int32_t col = key.first * s + c - window_.cell_ix0;
        if (col >= 0 && col < m.width) m.cells[static_cast<size_t>(row) * m.width + col] = cells[static_cast<size_t>(r) * s + c];
      }
    }
  }
  return m;
}

}  // namespace rbpf
