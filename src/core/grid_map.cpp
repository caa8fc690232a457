#include "core/grid_map.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>

namespace rbpf {

const MapCell GridMap::kEmptyCell{};

GridMap::GridMap(double delta_m, MemoryCounter* counter)
    : delta_m_(delta_m),
      inv_delta_(1.0 / delta_m),
      mean_unit_m_(delta_m / MapCell::kMeanScale),
      counter_(counter) {}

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

GridMap::Tile& GridMap::writable_tile(int ix, int iy) {
  const int tx = ix >> kTileBits, ty = iy >> kTileBits;
  grow_to_include(tx, ty);
  std::shared_ptr<Tile>& slot =
      tiles_[static_cast<size_t>(ty - tile_y0_) * tiles_w_ + (tx - tile_x0_)];
  if (!slot)
    slot = allocate_counted<Tile>(counter_);
  else if (slot.use_count() > 1)  // shared with another particle: copy on write
    slot = allocate_counted<Tile>(counter_, *slot);
  else  // sole owner: order our writes after any other owner's last reads
    std::atomic_thread_fence(std::memory_order_acquire);
  return *slot;
}

void GridMap::grow_to_include(int tx, int ty) {
  if (tiles_w_ > 0 && tx >= tile_x0_ && tx < tile_x0_ + tiles_w_ && ty >= tile_y0_ &&
      ty < tile_y0_ + tiles_h_)
    return;
  // Grow with a margin so a robot driving in one direction re-allocates the
  // index rarely (amortised O(1) per new tile row).
  constexpr int kMargin = 4;
  int x0 = tx - kMargin, x1 = tx + kMargin + 1, y0 = ty - kMargin, y1 = ty + kMargin + 1;
  if (tiles_w_ > 0) {
    x0 = std::min(x0, tile_x0_);
    y0 = std::min(y0, tile_y0_);
    x1 = std::max(x1, tile_x0_ + tiles_w_);
    y1 = std::max(y1, tile_y0_ + tiles_h_);
  }
  const int w = x1 - x0, h = y1 - y0;
  std::vector<std::shared_ptr<Tile>> grown(static_cast<size_t>(w) * h);
  for (int y = 0; y < tiles_h_; ++y)
    for (int x = 0; x < tiles_w_; ++x)
      grown[static_cast<size_t>(y + tile_y0_ - y0) * w + (x + tile_x0_ - x0)] =
          std::move(tiles_[static_cast<size_t>(y) * tiles_w_ + x]);
  tiles_ = std::move(grown);
  tile_x0_ = x0;
  tile_y0_ = y0;
  tiles_w_ = w;
  tiles_h_ = h;
}

size_t GridMap::tile_count() const {
  size_t n = 0;
  for (const auto& t : tiles_) n += t != nullptr;
  return n;
}

}  // namespace rbpf
