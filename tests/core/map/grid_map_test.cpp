// GridMap: cell indexing (cell i centred on i * delta), endpoint counting and
// the running mean kept relative to the cell centre, empty reads outside,
// unbounded growth in every direction, and copy-on-write tile sharing.
#include "core/map/grid_map.h"

#include <gtest/gtest.h>

#include <iterator>
#include <memory>
#include <set>

namespace rbpf {
namespace {

std::set<const GridMap::Tile*> tile_set(const GridMap& m) {
  std::set<const GridMap::Tile*> s;
  m.for_each_tile([&](const GridMap::Tile* t) { s.insert(t); });
  return s;
}

std::set<const GridMap::Block*> block_set(const GridMap& m) {
  std::set<const GridMap::Block*> s;
  m.for_each_block([&](const GridMap::Block* b) { s.insert(b); });
  return s;
}

TEST(GridMapTest, WorldToCellRoundsToTheNearestCentre) {
  const GridMap m(0.05);
  EXPECT_EQ(0.05, m.delta_m());
  // Cell i covers [(i - 0.5) delta, (i + 0.5) delta): 0.025 is the boundary.
  EXPECT_EQ(0, m.world_to_cell(0.0));
  EXPECT_EQ(0, m.world_to_cell(0.024));
  EXPECT_EQ(1, m.world_to_cell(0.026));
  EXPECT_EQ(0, m.world_to_cell(-0.024));
  EXPECT_EQ(-1, m.world_to_cell(-0.026));
  EXPECT_EQ(1, m.world_to_cell(0.074));
  EXPECT_EQ(2, m.world_to_cell(0.076));
  EXPECT_EQ(20, m.world_to_cell(1.0));
  EXPECT_EQ(-1000, m.world_to_cell(-50.0));
  EXPECT_EQ(-1001, m.world_to_cell(-50.03));
  EXPECT_DOUBLE_EQ(0.15, m.cell_centre(3));
  EXPECT_DOUBLE_EQ(-0.1, m.cell_centre(-2));
  // A coarser map: cell 1 is centred on 0.2 and spans [0.1, 0.3).
  const GridMap coarse(0.2);
  EXPECT_EQ(1, coarse.world_to_cell(0.29));
  EXPECT_EQ(1, coarse.world_to_cell(0.11));
  EXPECT_EQ(0, coarse.world_to_cell(0.09));
}

TEST(GridMapTest, EndpointHitsAndRunningMean) {
  GridMap m(0.05);
  // (1.01, 0.52) falls in cell (20, 10), centred on (1.00, 0.50).
  m.add_endpoint(1.01, 0.52);
  const MapCell& c = m.cell(20, 10);
  EXPECT_EQ(1u, c.hits);
  EXPECT_NEAR(0.01, m.mean_dx_m(c), 1e-6);
  EXPECT_NEAR(0.02, m.mean_dy_m(c), 1e-6);
  // A second endpoint (0.99, 0.48) in the same cell: offsets (-0.01, -0.02);
  // the mean of the two offsets is (0, 0).
  m.add_endpoint(0.99, 0.48);
  EXPECT_EQ(2u, m.cell(20, 10).hits);
  EXPECT_NEAR(0.0, m.mean_dx_m(m.cell(20, 10)), 1e-6);
  EXPECT_NEAR(0.0, m.mean_dy_m(m.cell(20, 10)), 1e-6);
  // A third, (1.02, 0.51): mean offset ((0.01 - 0.01 + 0.02) / 3, (0.02 - 0.02 + 0.01) / 3).
  m.add_endpoint(1.02, 0.51);
  EXPECT_EQ(3u, m.cell(20, 10).hits);
  EXPECT_NEAR(0.02 / 3, m.mean_dx_m(m.cell(20, 10)), 1e-6);
  EXPECT_NEAR(0.01 / 3, m.mean_dy_m(m.cell(20, 10)), 1e-6);
  // Neighbours are untouched.
  EXPECT_EQ(0u, m.cell(21, 10).hits);
  EXPECT_EQ(0u, m.cell(20, 9).hits);
}

TEST(GridMapTest, MeanIsRelativeToTheCellCentreFarFromTheOrigin) {
  // 1 km away a float could not hold the absolute position to 1 mm, but the
  // offset from the cell centre it can: (1000.013, -999.988) is cell
  // (20000, -19999.76 -> -20000), offsets (0.013, 0.012).
  GridMap m(0.05);
  m.add_endpoint(1000.013, -999.988);
  const MapCell& c = m.cell(20000, -20000);
  EXPECT_EQ(1u, c.hits);
  EXPECT_NEAR(0.013, m.mean_dx_m(c), 1e-6);
  EXPECT_NEAR(0.012, m.mean_dy_m(c), 1e-6);
}

TEST(GridMapTest, ReadingOutsideGivesAnEmptyCell) {
  GridMap m(0.05);
  EXPECT_EQ(0u, m.cell(0, 0).hits);  // nothing allocated at all
  EXPECT_EQ(0u, m.cell(-7, 123456).hits);
  m.add_endpoint(0.0, 0.0);
  EXPECT_EQ(1u, m.cell(0, 0).hits);
  // Far outside the tile index in every direction.
  for (int ix : {-100000, 100000})
    for (int iy : {-100000, 0, 100000}) {
      const MapCell& c = m.cell(ix, iy);
      EXPECT_EQ(0u, c.hits);
      EXPECT_EQ(0.0, m.mean_dx_m(c));
      EXPECT_EQ(0.0, m.mean_dy_m(c));
    }
  // Inside the index (it grows with a margin) but in a tile never written.
  EXPECT_EQ(0u, m.cell(GridMap::kTileSize, 0).hits);
  EXPECT_EQ(0u, m.cell(-1, -1).hits);
  EXPECT_EQ(1u, m.tile_count());
}

TEST(GridMapTest, GrowsIntoNegativeAndPositiveCoordinates) {
  GridMap m(0.05);
  m.add_endpoint(-50.0, -50.0);  // cell (-1000, -1000)
  EXPECT_EQ(1u, m.cell(-1000, -1000).hits);
  m.add_endpoint(50.0, 50.0);  // cell (1000, 1000): the index now spans 100 m
  m.add_endpoint(-50.0, 50.0);
  m.add_endpoint(50.0, -50.0);
  m.add_endpoint(-50.0, -50.0);
  EXPECT_EQ(2u, m.cell(-1000, -1000).hits);  // survived the re-indexing
  EXPECT_EQ(1u, m.cell(1000, 1000).hits);
  EXPECT_EQ(1u, m.cell(-1000, 1000).hits);
  EXPECT_EQ(1u, m.cell(1000, -1000).hits);
  EXPECT_EQ(0u, m.cell(0, 0).hits);
  EXPECT_EQ(4u, m.tile_count());
}

TEST(GridMapTest, TileCount) {
  GridMap m(0.05);
  EXPECT_EQ(0u, m.tile_count());
  EXPECT_EQ(6u * GridMap::kTileSize * GridMap::kTileSize, GridMap::tile_bytes());
  m.add_endpoint(0.0, 0.0);  // cell (0, 0): tile (0, 0)
  EXPECT_EQ(1u, m.tile_count());
  ASSERT_EQ(16, GridMap::kTileSize);
  m.add_endpoint(0.75, 0.75);  // cell (15, 15): still tile (0, 0)
  EXPECT_EQ(1u, m.tile_count());
  m.add_endpoint(0.80, 0.0);  // cell (16, 0): tile (1, 0)
  EXPECT_EQ(2u, m.tile_count());
  m.add_endpoint(-0.05, 0.0);  // cell (-1, 0): tile (-1, 0)
  EXPECT_EQ(3u, m.tile_count());
  m.add_endpoint(0.0, -0.05);  // cell (0, -1): tile (0, -1)
  EXPECT_EQ(4u, m.tile_count());
  EXPECT_EQ(4u, tile_set(m).size());
}

TEST(GridMapTest, CopyOnWrite) {
  GridMap original(0.05);
  original.add_endpoint(0.0, 0.0);  // tile (0, 0)
  original.add_endpoint(5.0, 0.0);  // cell (100, 0): tile (3, 0)
  const std::set<const GridMap::Tile*> before = tile_set(original);
  ASSERT_EQ(2u, before.size());

  GridMap copy = original;
  EXPECT_EQ(before, tile_set(copy));  // a copy shares every tile

  copy.add_endpoint(0.01, 0.0);  // writes tile (0, 0) of the copy only
  EXPECT_EQ(1u, original.cell(0, 0).hits);
  EXPECT_NEAR(0.0, original.mean_dx_m(original.cell(0, 0)), 1e-7);
  EXPECT_EQ(2u, copy.cell(0, 0).hits);
  EXPECT_NEAR(0.005, copy.mean_dx_m(copy.cell(0, 0)), 1e-6);
  EXPECT_EQ(before, tile_set(original));  // the original was not re-allocated

  const std::set<const GridMap::Tile*> after = tile_set(copy);
  EXPECT_EQ(2u, after.size());
  std::set<const GridMap::Tile*> shared;
  for (const GridMap::Tile* t : after)
    if (before.count(t)) shared.insert(t);
  EXPECT_EQ(1u, shared.size());  // tile (3, 0) is still shared...
  // ...it is the one holding cell (100, 0), in both maps; tile (0, 0) is not.
  EXPECT_EQ(&original.cell(100, 0), &copy.cell(100, 0));
  EXPECT_NE(&original.cell(0, 0), &copy.cell(0, 0));

  // Now each map owns its tile (0, 0) alone: a further write is in place.
  copy.add_endpoint(0.0, 0.0);
  original.add_endpoint(0.0, 0.0);
  EXPECT_EQ(after, tile_set(copy));
  EXPECT_EQ(before, tile_set(original));
  EXPECT_EQ(3u, copy.cell(0, 0).hits);
  EXPECT_EQ(2u, original.cell(0, 0).hits);

  // Writing the original's shared tile leaves the copy's untouched too.
  original.add_endpoint(5.0, 0.0);
  EXPECT_EQ(2u, original.cell(100, 0).hits);
  EXPECT_EQ(1u, copy.cell(100, 0).hits);
  EXPECT_NE(&original.cell(100, 0), &copy.cell(100, 0));
}

TEST(GridMapTest, CopyOfACopyChainSharesUntilWritten) {
  // Three generations of particles: writes to the grandchild never show in
  // the ancestors, and tiles nobody wrote stay one allocation.
  GridMap a(0.05);
  a.add_endpoint(0.0, 0.0);
  a.add_endpoint(3.0, 3.0);
  GridMap b = a;
  GridMap c = b;
  c.add_endpoint(3.0, 3.0);
  EXPECT_EQ(1u, a.cell(60, 60).hits);
  EXPECT_EQ(1u, b.cell(60, 60).hits);
  EXPECT_EQ(2u, c.cell(60, 60).hits);
  EXPECT_EQ(&a.cell(0, 0), &b.cell(0, 0));
  EXPECT_EQ(&a.cell(0, 0), &c.cell(0, 0));
  EXPECT_EQ(&a.cell(60, 60), &b.cell(60, 60));
  EXPECT_NE(&a.cell(60, 60), &c.cell(60, 60));
}

TEST(GridMapTest, BlocksAreSharedAndClonedOnWriteToo) {
  // A block is 16 x 16 tiles of 16 x 16 cells: 12.8 m at 5 cm. Cells (0, 0)
  // and (100, 0) are in block (0, 0), in tiles (0, 0) and (6, 0); cell
  // (1000, 0) (50 m) is in block (3, 0).
  GridMap original(0.05);
  EXPECT_EQ(256, GridMap::kBlockSize * GridMap::kTileSize);
  original.add_endpoint(0.0, 0.0);
  original.add_endpoint(5.0, 0.0);
  original.add_endpoint(50.0, 0.0);
  ASSERT_EQ(3u, original.tile_count());
  ASSERT_EQ(2u, original.block_count());
  const std::set<const GridMap::Block*> blocks_before = block_set(original);
  const std::set<const GridMap::Tile*> tiles_before = tile_set(original);

  GridMap copy = original;
  EXPECT_EQ(blocks_before, block_set(copy));  // a copy shares the blocks themselves

  // A write in block (0, 0) clones that block (the copy's pointers only) and
  // the tile written; the block's other tile and block (3, 0) stay shared.
  copy.add_endpoint(0.0, 0.0);
  EXPECT_EQ(blocks_before, block_set(original));
  const std::set<const GridMap::Block*> blocks_after = block_set(copy);
  ASSERT_EQ(2u, blocks_after.size());
  EXPECT_EQ(1u, blocks_after.count(*std::next(blocks_before.begin(), 0)) +
                    blocks_after.count(*std::next(blocks_before.begin(), 1)));
  EXPECT_EQ(&original.cell(100, 0), &copy.cell(100, 0));    // same block, unwritten tile
  EXPECT_EQ(&original.cell(1000, 0), &copy.cell(1000, 0));  // other block
  EXPECT_NE(&original.cell(0, 0), &copy.cell(0, 0));
  EXPECT_EQ(2u, copy.cell(0, 0).hits);
  EXPECT_EQ(1u, original.cell(0, 0).hits);
  EXPECT_EQ(tiles_before, tile_set(original));

  // The copy now owns its block (0, 0): writing the tile it still shares
  // there clones that tile, not the block again.
  copy.add_endpoint(5.0, 0.0);
  EXPECT_EQ(blocks_after, block_set(copy));
  EXPECT_NE(&original.cell(100, 0), &copy.cell(100, 0));
  EXPECT_EQ(1u, original.cell(100, 0).hits);
  EXPECT_EQ(2u, copy.cell(100, 0).hits);
}

TEST(GridMapTest, AMapOwnsOneBlockPointerPerBlockOfItsExtent) {
  // 100 m x 100 m explored: (100 m / 12.8 m rounded up, plus the margin)^2 block
  // pointers, however many tiles there are; a dense tile index would hold
  // one pointer per 0.8 m tile instead (about 256 times as many).
  GridMap m(0.05);
  for (int i = 0; i <= 100; ++i) {
    m.add_endpoint(i * 1.0, 0.0);
    m.add_endpoint(0.0, i * 1.0);
    m.add_endpoint(i * 1.0, 100.0);
    m.add_endpoint(100.0, i * 1.0);
  }
  const size_t tiles = m.tile_count();
  // The square's outline: 1 m apart, every endpoint is in its own 0.8 m tile,
  // 4 x 101 endpoints with the 4 corners counted twice.
  EXPECT_EQ(400u, tiles);
  const size_t pointers = m.index_bytes() / sizeof(std::shared_ptr<GridMap::Block>);
  EXPECT_LE(pointers, 12u * 12u);  // blocks -1..8 each way, with growth slack
  // Endpoints in cells 0..2000 each way: tiles 0..125, 126 x 16 cells.
  EXPECT_EQ(2016, m.extent_width_cells());
  EXPECT_EQ(2016, m.extent_height_cells());
  EXPECT_EQ(2016u * 2016u, m.extent_cells());
}

TEST(GridMapTest, ExtentIsTheTilesBoundingBox) {
  GridMap m(0.05);
  EXPECT_EQ(0u, m.extent_cells());
  m.add_endpoint(0.0, 0.0);  // cell (0, 0), tile (0, 0)
  EXPECT_EQ(16, m.extent_width_cells());
  EXPECT_EQ(16, m.extent_height_cells());
  m.add_endpoint(-0.05, 2.0);  // cell (-1, 40): tile (-1, 2)
  EXPECT_EQ(32, m.extent_width_cells());
  EXPECT_EQ(48, m.extent_height_cells());
  GridMap copy = m;  // a copy has its source's extent, and grows on its own
  copy.add_endpoint(5.0, 0.0);  // cell 100, tile 6
  EXPECT_EQ(32, m.extent_width_cells());
  EXPECT_EQ(8 * 16, copy.extent_width_cells());
}

}  // namespace
}  // namespace rbpf
