// The 3x3 window of map cells around a beam endpoint's cell, as both beam
// searches read it (core/beam_score.h in double, core/beam_score_f32.h in
// single precision): in place inside one tile, else gathered from the (at
// most four) tiles it spans.
#pragma once

#include "core/grid_map.h"

namespace rbpf::tile_window {

constexpr int kMask = GridMap::kTileSize - 1;

// The window around tile-local cell (lx, ly) lies in that one tile.
inline bool window_in_tile(int lx, int ly, int k) {
  return lx >= k && ly >= k && lx <= kMask - k && ly <= kMask - k;
}

inline const GridMap::Tile kNoTile{};  // all empty: stands in for a tile never written

// A 3x3 window as the search reads it: the centre cell and the distance
// between its rows (kTileSize in a tile, 3 in a gathered copy).
struct Window3 {
  const MapCell* centre;
  int stride;
};

// The 3x3 window around cell (ix, iy). Inside one tile it is read in place;
// across a tile border (about 1 beam in 4 with 16-cell tiles) its nine cells
// are copied into `g` from at most four tiles, one lookup each, instead of
// nine lookups. A tile never written reads as empty cells.
inline Window3 window3(const GridMap& map, int ix, int iy, MapCell* g) {
  const int lx = ix & kMask, ly = iy & kMask;
  if (window_in_tile(lx, ly, 1)) {
    const GridMap::Tile* t = map.tile_of(ix, iy);
    return {(t ? t : &kNoTile)->cells + (ly << GridMap::kTileBits) + lx, GridMap::kTileSize};
  }
  const bool split_x = lx == 0 || lx == kMask, split_y = ly == 0 || ly == kMask;
  const GridMap::Tile* t00 = map.tile_of(ix - 1, iy - 1);
  const GridMap::Tile* t01 = split_x ? map.tile_of(ix + 1, iy - 1) : t00;
  const GridMap::Tile* t10 = split_y ? map.tile_of(ix - 1, iy + 1) : t00;
  const GridMap::Tile* t11 = split_y ? (split_x ? map.tile_of(ix + 1, iy + 1) : t10) : t01;
  const int tx0 = (ix - 1) >> GridMap::kTileBits, ty0 = (iy - 1) >> GridMap::kTileBits;
  for (int dy = -1; dy <= 1; ++dy) {
    const int cy = iy + dy;
    const bool lower = (cy >> GridMap::kTileBits) == ty0;
    for (int dx = -1; dx <= 1; ++dx) {
      const int cx = ix + dx;
      const bool left = (cx >> GridMap::kTileBits) == tx0;
      const GridMap::Tile* t = lower ? (left ? t00 : t01) : (left ? t10 : t11);
      g[(dy + 1) * 3 + dx + 1] =
          t ? t->cells[((cy & kMask) << GridMap::kTileBits) | (cx & kMask)] : MapCell{};
    }
  }
  return {g + 4, 3};
}

}  // namespace rbpf::tile_window
