// MemoryAccount: the bytes the filter's data structures hold, counted as
// they are made (MemoryCounter) rather than measured from the process, so the
// memory budget (ParticleBudget) sees the same figure on every run and board.
//
// It owns the counters of map tiles, tile blocks and trajectory nodes (each
// must outlive everything counted in it: declare the account before the
// particles), and the bytes of the scans the trajectory keeps.
#pragma once

#include <cstddef>
#include <memory>
#include <vector>

#include "core/map/grid_map.h"
#include "core/common/laser_scan.h"
#include "core/common/memory_counter.h"
#include "core/filter/particle.h"

namespace rbpf {

// The memory the filter holds, counted from its data structures.
struct FilterMemory {
  size_t unique_tiles = 0;    // map tiles, each counted once however many particles share it
  size_t tile_bytes = 0;
  size_t unique_blocks = 0;     // blocks of tile pointers, each counted once
  size_t tile_index_bytes = 0;  // the blocks and every particle's block index
  size_t trajectory_nodes = 0;
  size_t trajectory_bytes = 0;  // nodes and the scans they keep
  size_t scan_record_bytes = 0;
  size_t back_end_bytes = 0;  // what the loop-closing back-end holds between updates
  size_t total_bytes() const {
    return tile_bytes + tile_index_bytes + trajectory_bytes + scan_record_bytes + back_end_bytes;
  }
};

class MemoryAccount {
 public:
  MemoryCounter* tiles() const { return tiles_.get(); }
  MemoryCounter* blocks() const { return blocks_.get(); }
  MemoryCounter* nodes() const { return nodes_.get(); }
  // A scan the trajectory keeps (for the rest of the run: every surviving
  // lineage passes through every update).
  void add_kept_scan(const LaserScan& scan);
  size_t kept_scan_bytes() const { return kept_scan_bytes_; }

  // Everything held: the counters, every particle's block index and the
  // particle array, and `scan_record_bytes` of per-scan records.
  FilterMemory measure(const std::vector<Particle>& particles, size_t scan_record_bytes) const;
  // Bytes render_map will need to draw `best_map` (kept free under a budget).
  size_t map_reserve_bytes(const GridMap& best_map) const;

 private:
  std::unique_ptr<MemoryCounter> tiles_ = std::make_unique<MemoryCounter>();
  std::unique_ptr<MemoryCounter> blocks_ = std::make_unique<MemoryCounter>();
  std::unique_ptr<MemoryCounter> nodes_ = std::make_unique<MemoryCounter>();
  size_t kept_scan_bytes_ = 0;
};

}  // namespace rbpf
