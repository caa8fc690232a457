#include "core/filter/memory_account.h"

#include <limits>

namespace rbpf {

void MemoryAccount::add_kept_scan(const LaserScan& s) {
  kept_scan_bytes_ += sizeof(LaserScan) + s.ranges_m.capacity() * sizeof(float) + 32;  // + control block
}

FilterMemory MemoryAccount::measure(const std::vector<Particle>& particles, size_t scan_record_bytes) const {
  FilterMemory m;
  m.unique_tiles = static_cast<size_t>(tiles_->objects.load());
  m.tile_bytes = static_cast<size_t>(tiles_->bytes.load());
  m.unique_blocks = static_cast<size_t>(blocks_->objects.load());
  m.tile_index_bytes = static_cast<size_t>(blocks_->bytes.load());
  for (const Particle& p : particles) m.tile_index_bytes += p.map.index_bytes();
  m.tile_index_bytes += particles.capacity() * sizeof(Particle);
  m.trajectory_nodes = static_cast<size_t>(nodes_->objects.load());
  m.trajectory_bytes = static_cast<size_t>(nodes_->bytes.load()) + kept_scan_bytes_;
  m.scan_record_bytes = scan_record_bytes;
  return m;
}

size_t MemoryAccount::map_reserve_bytes(const GridMap& map) const {
  // render_map: 4 B of counts and 1 B of image per cell, 1 B per pixel when
  // written, and a 40 B ray for each 4 B range kept. Its grid spans the best
  // map's endpoints (and the laser positions among them) plus one cell each
  // way: the tiles' bounding box with a one-cell ring.
  // In 64 bits, saturated: a 32-bit size_t wraps from ~1.3 km x 1.3 km at 5 cm.
  const double cells = static_cast<double>(map.extent_width_cells() + 2) *
                       static_cast<double>(map.extent_height_cells() + 2);
  const double bytes = cells * 6.0 + static_cast<double>(kept_scan_bytes_) * 10.0;
  const double most = static_cast<double>(std::numeric_limits<size_t>::max());
  return bytes >= most ? std::numeric_limits<size_t>::max() : static_cast<size_t>(bytes);
}

}  // namespace rbpf
