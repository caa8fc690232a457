// GridMap: one particle's map m^(i), an endpoint map made of copy-on-write tiles.
//
// As in GMapping's particle maps, a cell records only laser endpoints: how many
// fell into it and their mean position, kept relative to the cell centre in
// 16-bit fixed point (delta / 65534, under a micrometre at 5 cm cells), so a
// cell is 6 bytes and its precision does not depend on where it is. The
// scan matcher scores a beam against that mean, which gives sub-cell accuracy.
//
// Cell (ix, iy) is centred on (ix, iy) * delta_m. The map is unbounded: tiles
// of kTileSize² cells are created on first write and reading outside them gives
// an empty cell. Tiles are found through two levels: a dense index of blocks
// over the explored bounding box, growing in any direction as the robot
// explores, and in each block the pointers of its kBlockSize² tiles.
//
// Copying a GridMap shares every block, and through them every tile
// (reference counts are atomic). The first write into a shared block clones
// the block (its 256 tile pointers, 4 KiB), the first write to a shared tile
// clones the tile, so after resampling a child particle owns only the blocks
// and tiles its own scans changed; the rest stay the parent's. A particle
// costs one block pointer per 16 x 16 tiles of the bounding box, not one per tile.
// Tiles are 16 x 16 cells (1.5 KiB): a far endpoint makes a particle copy
// that little, so that many particles fit a memory budget on a large map
// (docs/design/memory.md).
// Thread-safety: distinct GridMap objects may be read and written from
// different threads even when they share blocks and tiles; one GridMap is not
// safe to write from two threads.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <type_traits>
#include <vector>

#include "core/common/memory_counter.h"

namespace rbpf {

// 6 bytes: the mean endpoint as a fixed-point fraction of a cell, and a count.
// Trivial on purpose: MapCell{} and a value-initialised Tile are all zeros, and
// the scan matcher's scratch windows (copies of cells across tile borders) are
// left uninitialised, not cleared on every beam search.
struct MapCell {
  static constexpr double kMeanScale = 65534.0;  // [-0.5, 0.5] cell -> [-32767, 32767]
  int16_t mean_x;  // (mean endpoint - cell centre) / delta * kMeanScale
  int16_t mean_y;
  uint16_t hits;   // endpoints counted; saturates (the mean is then kept)
};
static_assert(std::is_trivial_v<MapCell>);

class GridMap {
 public:
  static constexpr int kTileBits = 4;
  static constexpr int kTileSize = 1 << kTileBits;  // cells per tile side
  static constexpr int kBlockBits = 4;
  static constexpr int kBlockSize = 1 << kBlockBits;  // tiles per block side
  struct Tile {
    MapCell cells[kTileSize * kTileSize];
  };
  struct Block {
    std::shared_ptr<Tile> tiles[kBlockSize * kBlockSize];  // row-major; null: never written
  };

  // Tiles are counted in `tile_counter`, blocks in `block_counter`, when
  // given (each must outlive every copy).
  explicit GridMap(double delta_m, MemoryCounter* tile_counter = nullptr,
                   MemoryCounter* block_counter = nullptr);

  double delta_m() const { return delta_m_; }
  // floor(w / delta + 0.5), without a libm call on the hot path.
  int world_to_cell(double w) const {
    const double v = w * inv_delta_ + 0.5;
    const int i = static_cast<int>(v);  // truncates toward zero
    return i - (v < i);
  }
  double cell_centre(int i) const { return i * delta_m_; }
  // The mean endpoint of `c`, relative to its cell centre [m].
  double mean_dx_m(const MapCell& c) const { return c.mean_x * mean_unit_m_; }
  double mean_dy_m(const MapCell& c) const { return c.mean_y * mean_unit_m_; }
  double mean_unit_m() const { return mean_unit_m_; }  // metres per fixed-point unit

  // The cell at (ix, iy); an empty cell where nothing was recorded.
  const MapCell& cell(int ix, int iy) const {
    const Tile* t = tile_of(ix, iy);
    if (!t) return kEmptyCell;
    return t->cells[((iy & (kTileSize - 1)) << kTileBits) | (ix & (kTileSize - 1))];
  }

  // The tile holding cell (ix, iy); nullptr where nothing was recorded. Its
  // cell (ix, iy) is cells[((iy & (kTileSize-1)) << kTileBits) | (ix & (kTileSize-1))].
  const Tile* tile_of(int ix, int iy) const { return tile_lookup()(ix, iy); }

  // tile_of as a value: the block index's bounds and pointer copied once, for
  // a search that looks up many tiles of a map it does not change (and whose
  // stores the compiler cannot prove leave the map's members alone).
  struct TileLookup {
    int block_x0, block_y0;
    unsigned blocks_w, blocks_h;
    const std::shared_ptr<Block>* blocks;
    const Tile* operator()(int ix, int iy) const {
      const int tx = ix >> kTileBits, ty = iy >> kTileBits;
      const unsigned bx = static_cast<unsigned>((tx >> kBlockBits) - block_x0);
      const unsigned by = static_cast<unsigned>((ty >> kBlockBits) - block_y0);
      if (bx >= blocks_w || by >= blocks_h) return nullptr;
      const Block* b = blocks[static_cast<size_t>(by) * blocks_w + bx].get();
      if (!b) return nullptr;
      return b->tiles[((ty & (kBlockSize - 1)) << kBlockBits) | (tx & (kBlockSize - 1))].get();
    }
  };
  TileLookup tile_lookup() const {
    return {block_x0_, block_y0_, static_cast<unsigned>(blocks_w_), static_cast<unsigned>(blocks_h_),
            blocks_.data()};
  }

  // Records a laser endpoint at world (x, y): hits += 1, running mean updated.
  void add_endpoint(double x, double y);

  // Memory accounting ------------------------------------------------------------
  size_t tile_count() const;                // tiles this map references
  size_t block_count() const;               // blocks this map references
  // This map's own block index (the blocks and tiles are counted apart, once).
  size_t index_bytes() const { return blocks_.capacity() * sizeof(blocks_[0]); }
  // Calls f(const Tile*) for each referenced tile (for de-duplicated counting).
  template <typename F>
  void for_each_tile(F&& f) const {
    for (const auto& b : blocks_)
      if (b)
        for (const auto& t : b->tiles)
          if (t) f(t.get());
  }
  // Calls f(const Block*) for each referenced block.
  template <typename F>
  void for_each_block(F&& f) const {
    for (const auto& b : blocks_)
      if (b) f(b.get());
  }
  static constexpr size_t tile_bytes() { return sizeof(Tile); }
  // The bounding box of the tiles written, in cells: what a dense grid over
  // this map's endpoints needs, to within a tile each way (0 x 0 when empty).
  int64_t extent_width_cells() const { return extent(tile_x0_, tile_x1_); }
  int64_t extent_height_cells() const { return extent(tile_y0_, tile_y1_); }
  uint64_t extent_cells() const {
    return static_cast<uint64_t>(extent_width_cells()) * static_cast<uint64_t>(extent_height_cells());
  }

 private:
  static int64_t extent(int t0, int t1) {
    return t1 < t0 ? 0 : (static_cast<int64_t>(t1) - t0 + 1) * kTileSize;
  }
  Tile& writable_tile(int ix, int iy);
  void include_tile(int tx, int ty);  // grows the tiles' bounding box
  void grow_to_include(int bx, int by);

  static const MapCell kEmptyCell;
  double delta_m_;
  double inv_delta_;
  double mean_unit_m_;
  MemoryCounter* tile_counter_;
  MemoryCounter* block_counter_;
  int block_x0_ = 0, block_y0_ = 0;  // block coordinates of blocks_[0]
  int blocks_w_ = 0, blocks_h_ = 0;
  std::vector<std::shared_ptr<Block>> blocks_;  // row-major, blocks_w_ * blocks_h_
  // Tile coordinates of the tiles written, inclusive; x1 < x0 while empty.
  int tile_x0_ = 0, tile_y0_ = 0, tile_x1_ = -1, tile_y1_ = -1;
};

}  // namespace rbpf
