// MapTiler: a growing map as fixed, world-aligned tiles, and the tiles that
// changed since the last look; MapAssembler: the same map rebuilt from tiles.
//
// Cells are the SLAM grid's: global cell (ix, iy) is centred on
// (ix, iy) * resolution_m, and tile (tx, ty) holds the global cells
// [tx * S, (tx + 1) * S) x [ty * S, (ty + 1) * S) for tile size S. Tiles do
// not move when the map's bounding box grows, so an unchanged region is never
// sent again. Cells of a tile outside the map window are unknown (-1).
// No I/O here: the LCM bridge compresses and sends what this computes.
#pragma once

#include <cstdint>
#include <map>
#include <set>
#include <utility>
#include <vector>

#include "core/map/map_image.h"

namespace rbpf {

// Where a MapImage lies on the global cell grid.
struct MapWindow {
  double resolution_m = 0.05;
  int32_t cell_ix0 = 0;  // global index of column 0
  int32_t cell_iy0 = 0;  // global index of row 0
  int32_t width = 0;
  int32_t height = 0;
  double origin_x_m = 0.0;  // as MapImage: lower-left corner of cell (0, 0)
  double origin_y_m = 0.0;
};

MapWindow window_of(const MapImage& map);

using TileKey = std::pair<int32_t, int32_t>;  // (tx, ty)

struct MapTile {
  int32_t tx = 0;
  int32_t ty = 0;
  std::vector<int8_t> cells;  // S * S, row-major, row 0 at the lowest y

  bool all_unknown() const;
  TileKey key() const { return {tx, ty}; }
};

class MapTiler {
 public:
  // tile_size_cells must be > 0.
  explicit MapTiler(int tile_size_cells);

  int tile_size() const { return tile_size_; }

  // The tiles whose cells differ from what the receiver holds after the
  // previous changed() or keyframe(): changed tiles, new tiles that are not
  // all unknown, and (all unknown) tiles that were sent but have left the map
  // or become unknown again.
  std::vector<MapTile> changed(const MapImage& map);

  // Every tile of the map that is not all unknown. A receiver that applies a
  // complete keyframe and clears the tiles it lacks holds exactly `map`.
  std::vector<MapTile> keyframe(const MapImage& map);

 private:
  std::vector<MapTile> tiles_of(const MapImage& map) const;

  int tile_size_;
  std::map<TileKey, std::vector<int8_t>> sent_;  // never an all-unknown tile
};

class MapAssembler {
 public:
  explicit MapAssembler(int tile_size_cells) : tile_size_(tile_size_cells) {}

  void set_window(const MapWindow& window) { window_ = window; }
  // Stores the tile (an all-unknown tile erases it). Cells must hold S * S values.
  void apply(const MapTile& tile);
  // Drops every tile not in `keep` (after a complete keyframe).
  void retain_only(const std::set<TileKey>& keep);
  size_t tile_count() const { return tiles_.size(); }

  // The map in the current window.
  MapImage image() const;

 private:
  int tile_size_;
  MapWindow window_;
  std::map<TileKey, std::vector<int8_t>> tiles_;
};

}  // namespace rbpf
