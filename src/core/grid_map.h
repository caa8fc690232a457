// GridMap: one particle's map m^(i), an endpoint map made of copy-on-write tiles.
//
// As in GMapping's particle maps, a cell records only laser endpoints: how many
// fell into it and their mean position (kept relative to the cell centre, so
// float precision does not depend on how far the cell is from the origin). The
// scan matcher scores a beam against that mean, which gives sub-cell accuracy.
//
// Cell (ix, iy) is centred on (ix, iy) * delta_m. The map is unbounded: tiles
// of kTileSize² cells are created on first write, the tile index grows in any
// direction as the robot explores, and reading outside it gives an empty cell.
//
// Copying a GridMap shares every tile (reference counts are atomic). The
// first write to a shared tile clones it, so after resampling a child particle
// owns only the tiles its own scans changed; the rest stay the parent's.
// Thread-safety: distinct GridMap objects may be read and written from
// different threads even when they share tiles; one GridMap is not safe to
// write from two threads.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/memory_counter.h"

namespace rbpf {

struct MapCell {
  float mean_dx = 0.0f;  // mean endpoint minus cell centre [m]
  float mean_dy = 0.0f;
  uint32_t hits = 0;     // endpoints counted
};

class GridMap {
 public:
  static constexpr int kTileBits = 5;
  static constexpr int kTileSize = 1 << kTileBits;  // cells per tile side
  struct Tile {
    MapCell cells[kTileSize * kTileSize];
  };

  // Tiles are counted in `counter` when given (it must outlive every copy).
  explicit GridMap(double delta_m, MemoryCounter* counter = nullptr);

  double delta_m() const { return delta_m_; }
  int world_to_cell(double w) const { return static_cast<int>(std::floor(w * inv_delta_ + 0.5)); }
  double cell_centre(int i) const { return i * delta_m_; }

  // The cell at (ix, iy); an empty cell where nothing was recorded.
  const MapCell& cell(int ix, int iy) const {
    const int tx = (ix >> kTileBits) - tile_x0_;
    const int ty = (iy >> kTileBits) - tile_y0_;
    if (static_cast<unsigned>(tx) >= static_cast<unsigned>(tiles_w_) ||
        static_cast<unsigned>(ty) >= static_cast<unsigned>(tiles_h_))
      return kEmptyCell;
    const Tile* t = tiles_[static_cast<size_t>(ty) * tiles_w_ + tx].get();
    if (!t) return kEmptyCell;
    return t->cells[((iy & (kTileSize - 1)) << kTileBits) | (ix & (kTileSize - 1))];
  }

  // Records a laser endpoint at world (x, y): hits += 1, running mean updated.
  void add_endpoint(double x, double y);

  // Memory accounting ------------------------------------------------------------
  size_t tile_count() const;                // tiles this map references
  size_t index_bytes() const { return tiles_.capacity() * sizeof(tiles_[0]); }
  // Calls f(const Tile*) for each referenced tile (for de-duplicated counting).
  template <typename F>
  void for_each_tile(F&& f) const {
    for (const auto& t : tiles_)
      if (t) f(t.get());
  }
  static constexpr size_t tile_bytes() { return sizeof(Tile); }
  // Cells in the bounding box of the tile index (what a dense copy would need).
  size_t extent_cells() const {
    return static_cast<size_t>(tiles_w_) * tiles_h_ * kTileSize * kTileSize;
  }

 private:
  Tile& writable_tile(int ix, int iy);
  void grow_to_include(int tx, int ty);

  static const MapCell kEmptyCell;
  double delta_m_;
  double inv_delta_;
  MemoryCounter* counter_;
  int tile_x0_ = 0, tile_y0_ = 0;  // tile coordinates of tiles_[0]
  int tiles_w_ = 0, tiles_h_ = 0;
  std::vector<std::shared_ptr<Tile>> tiles_;  // row-major, tiles_w_ * tiles_h_
};

}  // namespace rbpf
