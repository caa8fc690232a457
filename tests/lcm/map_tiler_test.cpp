// MapTiler / MapAssembler on maps small enough to tile by hand (tile size 2).
#include "lcm/map_tiler.h"

#include <gtest/gtest.h>

namespace rbpf {
namespace {

// A width x height map whose column 0 is global cell ix0 (origin (ix0 - 0.5) * 1 m).
MapImage make_map(int ix0, int iy0, int width, int height, int8_t fill = -1) {
  MapImage m;
  m.width = width;
  m.height = height;
  m.resolution_m = 1.0;
  m.origin_x_m = ix0 - 0.5;
  m.origin_y_m = iy0 - 0.5;
  m.cells.assign(static_cast<size_t>(width) * height, fill);
  return m;
}

MapImage rebuild(MapAssembler& a, const MapImage& m, const std::vector<MapTile>& tiles) {
  a.set_window(window_of(m));
  for (const MapTile& t : tiles) a.apply(t);
  return a.image();
}

TEST(MapTilerTest, WindowOfRecoversGlobalCellIndices) {
  const MapWindow w = window_of(make_map(-3, 7, 4, 2));
  EXPECT_EQ(w.cell_ix0, -3);
  EXPECT_EQ(w.cell_iy0, 7);
  EXPECT_EQ(w.width, 4);
  EXPECT_EQ(w.height, 2);
}

TEST(MapTilerTest, TilesAreAlignedToTheGlobalGrid) {
  // Columns -1..1 (3 cells) and rows 0..1 with tile size 2 touch tiles
  // tx = -1 (cells -2,-1) and tx = 0 (cells 0,1), ty = 0.
  MapImage m = make_map(-1, 0, 3, 2, 0);
  m.cells[0] = 100;  // global (-1, 0)
  MapTiler tiler(2);
  const std::vector<MapTile> tiles = tiler.keyframe(m);
  ASSERT_EQ(tiles.size(), 2u);
  EXPECT_EQ(tiles[0].tx, -1);
  EXPECT_EQ(tiles[0].ty, 0);
  // Tile -1 holds global columns -2 (outside: unknown) and -1.
  EXPECT_EQ(tiles[0].cells, (std::vector<int8_t>{-1, 100, -1, 0}));
  EXPECT_EQ(tiles[1].tx, 0);
  EXPECT_EQ(tiles[1].cells, (std::vector<int8_t>{0, 0, 0, 0}));
}

TEST(MapTilerTest, ChangedSendsOnlyWhatChanged) {
  MapImage m = make_map(0, 0, 4, 2, 0);
  MapTiler tiler(2);
  EXPECT_EQ(tiler.changed(m).size(), 2u);  // the first look: every known tile
  EXPECT_TRUE(tiler.changed(m).empty());   // nothing changed
  m.cells[3] = 100;                        // global (3, 0): tile (1, 0)
  const std::vector<MapTile> d = tiler.changed(m);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0].key(), TileKey(1, 0));
}

TEST(MapTilerTest, AllUnknownTilesAreNotSentUntilTheyWereKnown) {
  MapImage m = make_map(0, 0, 4, 2, -1);
  m.cells[0] = 0;
  MapTiler tiler(2);
  EXPECT_EQ(tiler.changed(m).size(), 1u);  // tile (1, 0) is all unknown
  m.cells[0] = -1;                         // the known cell becomes unknown again
  const std::vector<MapTile> d = tiler.changed(m);
  ASSERT_EQ(d.size(), 1u);
  EXPECT_TRUE(d[0].all_unknown());
}

TEST(MapTilerTest, GrowingAndShrinkingWindowsRebuildExactly) {
  MapTiler tiler(2);
  MapAssembler rx(2);
  MapImage a = make_map(0, 0, 3, 3, 0);
  a.cells[4] = 100;
  EXPECT_EQ(rebuild(rx, a, tiler.changed(a)).cells, a.cells);
  // The map grows to negative indices (the robot drove left and down).
  MapImage b = make_map(-3, -2, 6, 5, 0);
  b.cells[7] = 100;
  EXPECT_EQ(rebuild(rx, b, tiler.changed(b)).cells, b.cells);
  // The best particle changed and its map is smaller: tiles that left the
  // window come back unknown, so growing again shows no stale cells.
  MapImage c = make_map(0, 0, 2, 2, 0);
  EXPECT_EQ(rebuild(rx, c, tiler.changed(c)).cells, c.cells);
  MapImage d = make_map(-3, -2, 6, 5, -1);
  d.cells[0] = 0;
  EXPECT_EQ(rebuild(rx, d, tiler.changed(d)).cells, d.cells);
}

TEST(MapTilerTest, AKeyframeRepairsAReceiverThatMissedDeltas) {
  MapTiler tiler(2);
  MapAssembler rx(2);
  MapImage a = make_map(0, 0, 4, 4, 0);
  rebuild(rx, a, tiler.changed(a));
  MapImage b = a;
  b.cells[5] = 100;
  tiler.changed(b);  // lost on the way
  MapImage c = make_map(2, 0, 2, 4, 0);
  c.cells[0] = 100;
  tiler.changed(c);  // lost too
  EXPECT_NE(rebuild(rx, c, {}).cells, c.cells);
  const std::vector<MapTile> key = tiler.keyframe(c);
  std::set<TileKey> keys;
  for (const MapTile& t : key) keys.insert(t.key());
  rx.set_window(window_of(c));
  for (const MapTile& t : key) rx.apply(t);
  rx.retain_only(keys);
  EXPECT_EQ(rx.image().cells, c.cells);
  EXPECT_EQ(rx.tile_count(), key.size());
}

TEST(MapTilerTest, RejectsBadTileSizes) {
  EXPECT_THROW(MapTiler(0), std::invalid_argument);
  MapAssembler rx(2);
  EXPECT_THROW(rx.apply({0, 0, {1, 2, 3}}), std::invalid_argument);
}

}  // namespace
}  // namespace rbpf
