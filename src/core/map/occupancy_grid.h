// OccupancyGrid: the map that is written out, built by ray casting.
//
// Counting model (GMapping's PointAccumulator): every cell a beam passes
// through gets a visit; the cell a hit beam ends in gets a visit and a hit.
// occupancy = hits / visits. Cells are those of GridMap: (ix, iy) centred on
// (ix, iy) * delta_m. Rays are traced with Bresenham's line algorithm.
#pragma once

#include <cstdint>
#include <vector>

#include "core/map/map_image.h"
#include "core/map/map_options.h"
#include "core/map/scan_points.h"
#include "core/trajectory/trajectory_tree.h"

namespace rbpf {

class OccupancyGrid {
 public:
  // Covers cells [ix_min, ix_min + width) x [iy_min, iy_min + height).
  OccupancyGrid(double delta_m, int ix_min, int iy_min, int width, int height);

  // Traces the beam from world point (x0, y0) to (x1, y1). Cells outside the
  // grid are skipped.
  void add_ray(double x0, double y0, double x1, double y1, bool hit);

  uint32_t hits(int ix, int iy) const { return cells_[index(ix, iy)].hits; }
  uint32_t visits(int ix, int iy) const { return cells_[index(ix, iy)].visits; }

  // -1 unknown (never visited), 100 if hits / visits > occupied_threshold, else 0.
  MapImage to_image(double occupied_threshold) const;

 private:
  struct Counts {  // 4 bytes a cell; counts saturate at 65535 (the ratio stays)
    uint16_t hits = 0;
    uint16_t visits = 0;
  };
  static void bump(uint16_t& c) { c += c < UINT16_MAX; }
  size_t index(int ix, int iy) const {
    return static_cast<size_t>(iy - iy_min_) * width_ + (ix - ix_min_);
  }
  bool inside(int ix, int iy) const {
    return ix >= ix_min_ && iy >= iy_min_ && ix < ix_min_ + width_ && iy < iy_min_ + height_;
  }
  int cell_of(double w) const;

  double delta_m_;
  int ix_min_, iy_min_, width_, height_;
  std::vector<Counts> cells_;
};

// The map of a path: every node's scan ray-cast from its pose, on a grid just
// large enough to hold the poses and every hit (plus a one-cell border).
MapImage render_map(const std::vector<const TrajectoryNode*>& path, const SensorOptions& sensor,
                    const MapOptions& map);

}  // namespace rbpf
