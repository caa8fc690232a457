// Beam score search in single precision: the rule of core/matching/beam_score.h (the
// squared distance from each beam's endpoint to the nearest occupied cell
// mean in the 3x3 window around its cell) for the default window
// (kernel_size 1, no free-cell check), in float, with a four-lane NEON path.
//
// Why: ARMv7 NEON has no double lanes, so the double search on armhf is
// scalar VFP. In float one beam's window row (four cells, the fourth
// ignored) is one vld3 and a handful of four-lane operations
// (docs/design/matcher.md, "The float NEON twin"; docs/BOARDS.md has the counts). The armhf build's ScanMatcher uses it
// (kMatchInSinglePrecision); every other build keeps double.
//
// The rule, in a local frame, so that precision does not depend on where the
// robot is (a float has 24 bits: in metres in the world frame it would be
// 1 m coarse at 1e7 m). Everything is in cells of size δ, relative to the
// laser's cell o = world_to_cell(laser):
//   (x, y)    = laser / δ - o                 (double, then float)
//   (bx, by)  = beam endpoint in the laser frame / δ  (BeamPointF)
//   ex        = (x + c bx) - s by,  ey = (y + s bx) + c by
//   j         = floor(e + 1/2)                the endpoint's cell is o + j
//   f         = (e - j) K,  K = MapCell::kMeanScale (the fraction of a cell,
//               in the cell mean's fixed-point units)
// and for window cell (dx, dy) of mean (mx, my) (fixed point, as stored):
//   ax = dx K - fx,  ay = dy K - fy,  px = mx + ax,  py = my + ay
//   d² = (px px + py py) (u u)        u = δ / K  [m]
// (every operation one float rounding; min over the occupied cells; +inf
// where none is). Against the double search: the endpoint carries a float's
// 24 bits of its distance from the laser's cell (a few ulps: ~0.2 ppm, 10 µm
// for a 50 m beam), and a beam that close to a cell border may take the
// neighbouring window (the same map scored in double and float then differs
// for that beam); at 1e7 m from the origin as at it.
//
// beam_best_d2_f32 (the NEON path on ARMv7 NEON builds with RBPF_SIMD, else
// the scalar one) and beam_best_d2_f32_scalar give the same bits: the lanes
// do the same IEEE float operations in the same order (no FMA:
// -ffp-contract=off), the scalar twin flushes subnormal results to zero as
// ARMv7 NEON does (an output cannot tell: a subnormal d² times u u < 1 is
// 0 either way; the intermediates stay equal too), and the nearest cell is a
// min of numbers >= +0 (any order, any masking, the same bits). The NEON
// path loads each window row with one vld3 in place, across a tile border
// in x from both tiles (core/map/tile_window.h has the scalar reads).
#pragma once

#include <cstddef>

#include "core/matching/beam_score.h"
#include "core/map/grid_map.h"
#include "core/map/scan_points.h"

namespace rbpf {

// A beam's endpoint in the laser frame, in cells (BeamPoint x, y / δ).
struct BeamPointF {
  float x, y;
};

extern const char* const kBeamScoreF32Isa;  // "neon" or "scalar"

// true in the armhf build with RBPF_SIMD (the NEON path): its ScanMatcher
// matches in float where beam_f32_covers the window; every other build
// matches in double.
extern const bool kMatchInSinglePrecision;

// The windows the float search covers; others take the double search.
inline bool beam_f32_covers(const BeamWindow& w) { return w.kernel_size == 1 && !w.free_cell_check; }

// The NEON path reads the window of a cell at tile-local (lx, ly) in place,
// three rows of four cells from one tile, where this holds: the window lies
// in the tile and its last row's fourth cell too (not past the tile's last
// cell, which (14, 14) would read). Elsewhere it loads each row from the
// last four cells of a tile's row and the first four of the next tile's.
inline bool beam_f32_window_in_place(int lx, int ly) {
  constexpr int kLast = GridMap::kTileSize - 1;
  return lx >= 1 && lx <= kLast - 1 && ly >= 1 && ly <= kLast - 1 && !(lx == kLast - 1 && ly == kLast - 1);
}

// out[i] = beams[i]'s endpoint (x, y) times 1 / delta_m, rounded to float (subnormals to 0).
void beams_in_cells(const BeamPoint* beams, size_t n, double delta_m, BeamPointF* out);

// The laser's frame as the float search takes it: its cell o and the rest
// in the local frame (above). Made once per pose scored.
struct BeamFrameF32 {
  int ox = 0, oy = 0;      // the laser's cell
  float x = 0.0f, y = 0.0f;  // the laser / δ - o [cells]
  float c = 1.0f, s = 0.0f;  // cos and sin of its heading
  float uu = 0.0f;           // (δ / K)²: d² in fixed-point units² to m²
};
BeamFrameF32 beam_frame_f32(const GridMap& map, const BeamFrame& frame);

// out[i] = d² [m²] (the float's value) for beams [0, n), +inf where no cell
// of the window is occupied. Requires beam_f32_covers(window), the frame
// and the beams made for `map` (beam_frame_f32, beams_in_cells with
// map.delta_m()).
void beam_best_d2_f32(const GridMap& map, const BeamFrameF32& frame, const BeamPointF* beams,
                      size_t n, double* out);
void beam_best_d2_f32_scalar(const GridMap& map, const BeamFrameF32& frame,
                             const BeamPointF* beams, size_t n, double* out);

}  // namespace rbpf
