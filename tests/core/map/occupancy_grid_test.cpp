// OccupancyGrid: Bresenham rays counted by hand (every cell before the end is
// visited, a hit's end cell is visited and hit), the occupancy thresholds and
// image origin of to_image, and render_map on a two-node path.
#include "core/map/occupancy_grid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <memory>
#include <vector>

#include "core/common/laser_scan.h"
#include "core/slam_config.h"
#include "core/trajectory/trajectory_tree.h"

namespace rbpf {
namespace {

constexpr double kDelta = 0.05;

TEST(OccupancyGridTest, RayAlongARow) {
  // Cells are centred on i * 0.05: from cell 0 (x = 0) to cell 5 (x = 0.25).
  OccupancyGrid g(kDelta, 0, 0, 10, 2);
  g.add_ray(0.0, 0.0, 0.25, 0.0, true);
  for (int ix = 0; ix <= 4; ++ix) {
    EXPECT_EQ(1u, g.visits(ix, 0)) << ix;
    EXPECT_EQ(0u, g.hits(ix, 0)) << ix;
  }
  EXPECT_EQ(1u, g.visits(5, 0));
  EXPECT_EQ(1u, g.hits(5, 0));
  for (int ix = 6; ix < 10; ++ix) EXPECT_EQ(0u, g.visits(ix, 0)) << ix;
  for (int ix = 0; ix < 10; ++ix) EXPECT_EQ(0u, g.visits(ix, 1)) << ix;
}

TEST(OccupancyGridTest, RayWithoutAHitLeavesTheEndCellAlone) {
  OccupancyGrid g(kDelta, 0, 0, 10, 1);
  g.add_ray(0.0, 0.0, 0.25, 0.0, false);
  for (int ix = 0; ix <= 4; ++ix) EXPECT_EQ(1u, g.visits(ix, 0)) << ix;
  EXPECT_EQ(0u, g.visits(5, 0));
  EXPECT_EQ(0u, g.hits(5, 0));
}

TEST(OccupancyGridTest, RayBackwardsAndWithinOneCell) {
  OccupancyGrid g(kDelta, 0, 0, 10, 1);
  // From cell 5 back to cell 0: cells 5..1 visited, cell 0 hit.
  g.add_ray(0.25, 0.0, 0.0, 0.0, true);
  for (int ix = 1; ix <= 5; ++ix) EXPECT_EQ(1u, g.visits(ix, 0)) << ix;
  EXPECT_EQ(1u, g.visits(0, 0));
  EXPECT_EQ(1u, g.hits(0, 0));
  // Start and end in cell 8: one visit (with the hit), not two.
  g.add_ray(0.39, 0.0, 0.41, 0.0, true);
  EXPECT_EQ(1u, g.visits(8, 0));
  EXPECT_EQ(1u, g.hits(8, 0));
}

TEST(OccupancyGridTest, DiagonalRay) {
  // (0, 0) -> (0.15, 0.15): cells (0,0), (1,1), (2,2) visited, (3,3) hit;
  // nothing off the diagonal.
  OccupancyGrid g(kDelta, 0, 0, 5, 5);
  g.add_ray(0.0, 0.0, 0.15, 0.15, true);
  for (int iy = 0; iy < 5; ++iy)
    for (int ix = 0; ix < 5; ++ix) {
      const uint32_t want_visits = (ix == iy && ix <= 3) ? 1u : 0u;
      EXPECT_EQ(want_visits, g.visits(ix, iy)) << ix << "," << iy;
      EXPECT_EQ(ix == 3 && iy == 3 ? 1u : 0u, g.hits(ix, iy)) << ix << "," << iy;
    }
  // The anti-diagonal, towards -x.
  OccupancyGrid h(kDelta, -5, 0, 6, 5);
  h.add_ray(0.0, 0.0, -0.2, 0.2, true);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(1u, h.visits(-k, k)) << k;
  EXPECT_EQ(1u, h.hits(-4, 4));
  EXPECT_EQ(0u, h.visits(-1, 0));
  EXPECT_EQ(0u, h.visits(0, 1));
}

TEST(OccupancyGridTest, SteepRayVisitsOneCellPerRow) {
  // (0, 0) -> (0.1, 0.2), i.e. cell (0,0) to (2,4): a line of slope 2 gets one
  // cell per row, each within half a cell of x = y / 2, and no cell twice.
  OccupancyGrid g(kDelta, 0, 0, 3, 5);
  g.add_ray(0.0, 0.0, 0.1, 0.2, true);
  for (int iy = 0; iy < 4; ++iy) {
    int in_row = 0;
    for (int ix = 0; ix < 3; ++ix) {
      if (g.visits(ix, iy) == 0) continue;
      ++in_row;
      EXPECT_EQ(1u, g.visits(ix, iy));
      EXPECT_LE(std::fabs(ix - iy / 2.0), 0.5) << ix << "," << iy;
    }
    EXPECT_EQ(1, in_row) << "row " << iy;
  }
  EXPECT_EQ(1u, g.hits(2, 4));
  EXPECT_EQ(1u, g.visits(2, 4));
}

TEST(OccupancyGridTest, CellsOutsideTheGridAreSkipped) {
  OccupancyGrid g(kDelta, 0, 0, 3, 1);
  // Starts 5 cells left of the grid: cells -5..-1 are skipped, 0 and 1
  // visited, 2 hit.
  g.add_ray(-0.25, 0.0, 0.1, 0.0, true);
  EXPECT_EQ(1u, g.visits(0, 0));
  EXPECT_EQ(1u, g.visits(1, 0));
  EXPECT_EQ(1u, g.hits(2, 0));
  // Ends outside: the inside cells are visited, the hit is dropped.
  g.add_ray(0.0, 0.0, 0.5, 0.0, true);
  EXPECT_EQ(2u, g.visits(0, 0));
  EXPECT_EQ(2u, g.visits(1, 0));
  EXPECT_EQ(2u, g.visits(2, 0));
  EXPECT_EQ(1u, g.hits(2, 0));
}

TEST(OccupancyGridTest, ImageThresholdsAndOrigin) {
  OccupancyGrid g(kDelta, 0, 0, 10, 1);
  // Cell 5: one hit (ray A), then three free rays through it (B, C, D to cell
  // 8): hits / visits = 1 / 4 = 0.25. Cells 0..4 are 0/4, 6 and 7 are 0/3.
  g.add_ray(0.0, 0.0, 0.25, 0.0, true);
  for (int i = 0; i < 3; ++i) g.add_ray(0.0, 0.0, 0.40, 0.0, false);
  ASSERT_EQ(4u, g.visits(5, 0));
  ASSERT_EQ(1u, g.hits(5, 0));
  const MapImage at = g.to_image(0.25);  // 0.25 is not above 0.25: free
  const MapImage below = g.to_image(0.24);
  ASSERT_EQ(10, at.width);
  ASSERT_EQ(1, at.height);
  ASSERT_EQ(10u, at.cells.size());
  const std::vector<int8_t> free_5 = {0, 0, 0, 0, 0, 0, 0, 0, -1, -1};
  const std::vector<int8_t> occupied_5 = {0, 0, 0, 0, 0, 100, 0, 0, -1, -1};
  EXPECT_EQ(free_5, at.cells);
  EXPECT_EQ(occupied_5, below.cells);
  // Another hit makes it 2/5 = 0.4 > 0.25.
  g.add_ray(0.0, 0.0, 0.25, 0.0, true);
  EXPECT_EQ(occupied_5, g.to_image(0.25).cells);

  // The origin is the lower-left corner of cell (ix_min, iy_min):
  // ((ix_min - 0.5) delta, (iy_min - 0.5) delta).
  const MapImage img = OccupancyGrid(kDelta, -2, 3, 4, 2).to_image(0.25);
  EXPECT_EQ(4, img.width);
  EXPECT_EQ(2, img.height);
  EXPECT_DOUBLE_EQ(kDelta, img.resolution_m);
  EXPECT_DOUBLE_EQ(-0.125, img.origin_x_m);
  EXPECT_DOUBLE_EQ(0.125, img.origin_y_m);
  EXPECT_EQ(std::vector<int8_t>(8, -1), img.cells);
}

TEST(OccupancyGridTest, ImageIsRowMajorWithRowZeroAtTheLowestY) {
  // Grid cells [-1, 2) x [10, 12): a hit in cell (1, 11) is column 2, row 1.
  OccupancyGrid g(kDelta, -1, 10, 3, 2);
  g.add_ray(0.05, 0.55, 0.05, 0.55, true);
  const MapImage img = g.to_image(0.25);
  EXPECT_EQ(100, img.at(2, 1));
  EXPECT_EQ(100, img.cells[1 * 3 + 2]);
  EXPECT_EQ(-1, img.at(2, 0));
  EXPECT_EQ(-1, img.at(0, 1));
}

TEST(OccupancyGridTest, RenderMapOfATwoNodePath) {
  SlamConfig config;
  config.delta_m = kDelta;
  config.max_range_m = 10.0;
  config.usable_range_m = 10.0;
  config.occupied_threshold = 0.25;

  // Node 0: robot at the origin facing +x, one beam of 0.5 m straight ahead:
  // a hit at (0.5, 0), cell (10, 0).
  auto scan0 = std::make_shared<LaserScan>();
  scan0->ranges_m = {0.5f};
  // Node 1: robot at (0.05, 0) facing +y with the laser mounted 5 cm to its
  // right, i.e. at (0.1, 0) in the world. Beam 0 (straight ahead, +y) hits at
  // (0.1, 0.3), cell (2, 6); beam 1 (to the left, -x) has no return: a 10 m
  // free ray that does not extend the map.
  auto scan1 = std::make_shared<LaserScan>();
  scan1->laser_offset = {0.0, -0.05, 0.0};
  scan1->angle_increment_rad = kPi / 2;
  scan1->ranges_m = {0.3f, std::numeric_limits<float>::infinity()};
  const auto n0 = std::make_shared<const TrajectoryNode>(Pose2{0, 0, 0}, 0, scan0, nullptr);
  const auto n1 = std::make_shared<const TrajectoryNode>(Pose2{0.05, 0, kPi / 2}, 1, scan1, n0);

  const MapImage img = render_map(lineage(n1.get()), config, config);
  // Extent: laser positions and hits span cells x 0..10, y 0..6; plus a
  // one-cell border: x -1..11 (13 columns), y -1..7 (9 rows).
  ASSERT_EQ(13, img.width);
  ASSERT_EQ(9, img.height);
  EXPECT_DOUBLE_EQ(-0.075, img.origin_x_m);  // (-1 - 0.5) * 0.05
  EXPECT_DOUBLE_EQ(-0.075, img.origin_y_m);
  EXPECT_DOUBLE_EQ(kDelta, img.resolution_m);

  // Expected image, cell (ix, iy) at column ix + 1, row iy + 1.
  std::vector<int8_t> want(13 * 9, -1);
  auto set = [&](int ix, int iy, int8_t v) { want[static_cast<size_t>(iy + 1) * 13 + (ix + 1)] = v; };
  for (int ix = 0; ix <= 9; ++ix) set(ix, 0, 0);  // node 0's beam: free ...
  set(10, 0, 100);                                // ... up to its hit
  for (int iy = 1; iy <= 5; ++iy) set(2, iy, 0);  // node 1's beam: free ...
  set(2, 6, 100);                                 // ... up to its hit
  set(-1, 0, 0);  // the no-return ray towards -x, clipped by the grid's border
  EXPECT_EQ(want, img.cells);
}

TEST(OccupancyGridTest, RenderMapOfNothing) {
  const SlamConfig config;
  const MapImage empty = render_map({}, config, config);
  EXPECT_EQ(0, empty.width);
  EXPECT_EQ(0, empty.height);
  EXPECT_TRUE(empty.cells.empty());
  // A node without a scan contributes nothing either.
  const TrajectoryNode bare(Pose2{1, 1, 0}, 0, nullptr, nullptr);
  EXPECT_TRUE(render_map({&bare}, config, config).cells.empty());
}

}  // namespace
}  // namespace rbpf
