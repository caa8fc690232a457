// MapImage: an occupancy grid as a robotics user sees it (ROS OccupancyGrid
// semantics), the hand-off from the core to the map writers and the LCM bridge.
//
// Row-major, row 0 is the lowest y. Cell (col, row) covers the square whose
// lower-left corner is origin + (col, row) * resolution_m. Values: -1 unknown,
// 0..100 occupancy probability in percent.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

namespace rbpf {

struct MapImage {
  int width = 0;
  int height = 0;
  double resolution_m = 0.05;
  double origin_x_m = 0.0;  // world x of the lower-left corner of cell (0, 0)
  double origin_y_m = 0.0;
  std::vector<int8_t> cells;  // width * height values

  int8_t at(int col, int row) const { return cells[static_cast<size_t>(row) * width + col]; }
};

}  // namespace rbpf
