// The 3x3 window of map cells around a beam endpoint's cell, as the scalar
// and double-lane beam searches read it (core/matching/beam_score.h in double, the
// scalar twin of core/matching/beam_score_f32.h in float): three row pointers, and
// the tile cache they share.
#pragma once

#include <limits>

#include "core/map/grid_map.h"

namespace rbpf::tile_window {

constexpr int kBits = GridMap::kTileBits;
constexpr int kSize = GridMap::kTileSize;
constexpr int kMask = kSize - 1;

// The (2k+1)² window around tile-local cell (lx, ly) lies in that one tile.
inline bool window_in_tile(int lx, int ly, int k) {
  const int inner = kMask - 2 * k;  // it does where k <= l <= kMask - k in x and y
  return inner >= 0 && static_cast<unsigned>(lx - k) <= static_cast<unsigned>(inner) &&
         static_cast<unsigned>(ly - k) <= static_cast<unsigned>(inner);
}

// The last tile looked up: consecutive beams of a scan mostly end in the same
// tile, and comparing its coordinates is cheaper than the block index lookup.
struct TileCache {
  int tx = std::numeric_limits<int>::min();  // no tile: ix >> kBits is never this
  int ty = 0;
  const GridMap::Tile* tile = nullptr;
  const GridMap::Tile* operator()(const GridMap::TileLookup& tiles, int ix, int iy) {
    const int x = ix >> kBits, y = iy >> kBits;
    if (x != tx || y != ty) {
      tx = x;
      ty = y;
      tile = tiles(ix, iy);
    }
    return tile;
  }
};

inline const GridMap::Tile kNoTile{};  // all empty: stands in for a tile never written

// rows[r] points at the cell (ix - 1, iy - 1 + r), the first of that row's
// three cells, which are consecutive: in their tile, or in a gathered copy
// where the row crosses a tile border in x.
struct Window3 {
  const MapCell* rows[3];
};

// The 3x3 window around cell (ix, iy), read in place wherever its rows do not
// cross a tile border in x: inside one tile (about 3 beams in 4 with 16-cell
// tiles), or across a border in y only (each row in its own tile). Rows across
// a border in x (1 beam in 8) are copied into `g` (3 cells a row) from their
// two tiles; every tile is looked up once. A tile never written reads as
// empty cells. `cache` serves the window's tile where it lies in one.
inline Window3 window3(const GridMap::TileLookup& tile_of, TileCache& cache, int ix, int iy,
                       MapCell* g) {
  const int lx = ix & kMask, ly = iy & kMask;
  if (window_in_tile(lx, ly, 1)) {
    const GridMap::Tile* t = cache(tile_of, ix, iy);
    const MapCell* first = (t ? t : &kNoTile)->cells + ((ly - 1) << kBits) + lx - 1;
    return {{first, first + kSize, first + 2 * kSize}};
  }
  const bool split_x = lx == 0 || lx == kMask, split_y = ly == 0 || ly == kMask;
  const GridMap::Tile* lower_left = tile_of(ix - 1, iy - 1);
  const GridMap::Tile* upper_left = split_y ? tile_of(ix - 1, iy + 1) : lower_left;
  const GridMap::Tile* lower_right = split_x ? tile_of(ix + 1, iy - 1) : lower_left;
  const GridMap::Tile* upper_right =
      split_x ? (split_y ? tile_of(ix + 1, iy + 1) : lower_right) : upper_left;
  const int tx0 = (ix - 1) >> kBits, ty0 = (iy - 1) >> kBits;
  Window3 w;
  for (int r = 0; r < 3; ++r) {
    const int cy = iy - 1 + r;
    const bool lower = (cy >> kBits) == ty0;
    const GridMap::Tile* left = lower ? lower_left : upper_left;
    const int row = (cy & kMask) << kBits;
    if (!split_x) {
      w.rows[r] = (left ? left : &kNoTile)->cells + row + ((ix - 1) & kMask);
      continue;
    }
    const GridMap::Tile* right = lower ? lower_right : upper_right;
    MapCell* copy = g + 3 * r;
    for (int c = 0; c < 3; ++c) {
      const int cx = ix - 1 + c;
      const GridMap::Tile* t = (cx >> kBits) == tx0 ? left : right;
      copy[c] = t ? t->cells[row | (cx & kMask)] : MapCell{};
    }
    w.rows[r] = copy;
  }
  return w;
}

}  // namespace rbpf::tile_window
