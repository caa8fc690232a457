#include "core/map/grid_map.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

namespace rbpf {

const MapCell GridMap::kEmptyCell{};

GridMap::GridMap(double delta_m, MemoryCounter* tile_counter, MemoryCounter* block_counter)
    : delta_m_(delta_m),
      inv_delta_(1.0 / delta_m),
      mean_unit_m_(delta_m / MapCell::kMeanScale),
      tile_counter_(tile_counter),
      block_counter_(block_counter) {}

void GridMap::add_endpoint(double x, double y) {
  const int ix = world_to_cell(x), iy = world_to_cell(y);
  MapCell& c = writable_tile(ix, iy).cells[((iy & (kTileSize - 1)) << kTileBits) |
                                           (ix & (kTileSize - 1))];
  if (c.hits == std::numeric_limits<uint16_t>::max()) return;  // saturated: mean is settled
  c.hits += 1;
  // Running mean in cell units, rounded back to fixed point.
  const double inv_n = 1.0 / c.hits;
  auto update = [&](int16_t& mean, double offset_m) {
    const double m = mean + (offset_m / mean_unit_m_ - mean) * inv_n;
    mean = static_cast<int16_t>(std::clamp(std::lround(m), -32767L, 32767L));
  };
  update(c.mean_x, x - cell_centre(ix));
  update(c.mean_y, y - cell_centre(iy));
}

namespace {

// Makes `slot` this map's own: allocated if empty, cloned if another map
// shares it (copy on write). A sole owner orders its writes after any other
// former owner's last reads.
template <typename T>
T& own(std::shared_ptr<T>& slot, MemoryCounter* counter) {
  if (!slot)
    slot = allocate_counted<T>(counter);
  else if (slot.use_count() > 1)
    slot = allocate_counted<T>(counter, *slot);
  else
    std::atomic_thread_fence(std::memory_order_acquire);
  return *slot;
}

}  // namespace

GridMap::Tile& GridMap::writable_tile(int ix, int iy) {
  const int tx = ix >> kTileBits, ty = iy >> kTileBits;
  const int bx = tx >> kBlockBits, by = ty >> kBlockBits;
  grow_to_include(bx, by);
  // The block first: once it is ours, its tile pointers are ours to change, and
  // a tile it shares with another block (another map) is cloned below.
  Block& block = own(blocks_[static_cast<size_t>(by - block_y0_) * blocks_w_ + (bx - block_x0_)],
                     block_counter_);
  std::shared_ptr<Tile>& slot = block.tiles[((ty & (kBlockSize - 1)) << kBlockBits) | (tx & (kBlockSize - 1))];
  if (!slot) include_tile(tx, ty);  // a new tile (a clone was in the box already)
  return own(slot, tile_counter_);
}

void GridMap::include_tile(int tx, int ty) {
  if (tile_x1_ < tile_x0_) {
    tile_x0_ = tile_x1_ = tx;
    tile_y0_ = tile_y1_ = ty;
    return;
  }
  tile_x0_ = std::min(tile_x0_, tx);
  tile_x1_ = std::max(tile_x1_, tx);
  tile_y0_ = std::min(tile_y0_, ty);
  tile_y1_ = std::max(tile_y1_, ty);
}

void GridMap::grow_to_include(int bx, int by) {
  if (blocks_w_ > 0 && bx >= block_x0_ && bx < block_x0_ + blocks_w_ && by >= block_y0_ &&
      by < block_y0_ + blocks_h_)
    return;
  // Grow with a margin so a robot driving in one direction re-allocates the
  // index rarely (amortised O(1) per new block row).
  constexpr int kMargin = 1;
  int x0 = bx - kMargin, x1 = bx + kMargin + 1, y0 = by - kMargin, y1 = by + kMargin + 1;
  if (blocks_w_ > 0) {
    x0 = std::min(x0, block_x0_);
    y0 = std::min(y0, block_y0_);
    x1 = std::max(x1, block_x0_ + blocks_w_);
    y1 = std::max(y1, block_y0_ + blocks_h_);
  }
  const int w = x1 - x0, h = y1 - y0;
  std::vector<std::shared_ptr<Block>> grown(static_cast<size_t>(w) * h);
  for (int y = 0; y < blocks_h_; ++y)
    for (int x = 0; x < blocks_w_; ++x)
      grown[static_cast<size_t>(y + block_y0_ - y0) * w + (x + block_x0_ - x0)] =
          std::move(blocks_[static_cast<size_t>(y) * blocks_w_ + x]);
  blocks_ = std::move(grown);
  block_x0_ = x0;
  block_y0_ = y0;
  blocks_w_ = w;
  blocks_h_ = h;
}

size_t GridMap::tile_count() const {
  size_t n = 0;
  for_each_tile([&](const Tile*) { ++n; });
  return n;
}

size_t GridMap::block_count() const {
  size_t n = 0;
  for_each_block([&](const Block*) { ++n; });
  return n;
}

}  // namespace rbpf
