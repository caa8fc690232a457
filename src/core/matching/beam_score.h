// Beam score search: the per-beam half of the scan matcher's score (see "Beam score"
// in core/matching/scan_matcher.h), with SIMD versions chosen at compile time.
//
// beam_best_d2(map, frame, window, beams, n, out) writes, for each beam i in
// [0, n), out[i] = d², the squared distance from the beam's world endpoint e
// to the mean of the nearest qualifying cell in the (2k+1)² window around e's
// cell (the rule of ScanMatcher), or +inf where no cell qualifies. With the
// frame (x, y, c, s), e = (x + c bx - s by, y + s bx + c by); for cell (cx, cy)
// of mean offset (mx, my) in units u = GridMap::mean_unit_m() and size δ,
//     d² = (cx δ + mx u - ex)² + (cy δ + my u - ey)²,
// every sum evaluated left to right as written.
//
// For each beam: its endpoint and its cell floor(e / δ + 1/2)
// (GridMap::world_to_cell), then its window search. For kernel_size 1
// without the free-cell check (the defaults) a window is read in place as
// three row pointers wherever its rows do not cross a tile border in x (7
// beams in 8 with 16-cell tiles); a row that does is copied out of its two
// tiles, each tile looked up once. The SIMD versions work in blocks of 64
// beams and put one beam in each of two vector lanes: the endpoints two at a
// time, then the windows in pairs, computing
// every cell of the window and masking the empty ones instead of branching;
// other windows take the scalar search. Each lane does the same IEEE double
// operations in the same order as the scalar code, and the nearest cell is a
// min of numbers >= +0 (any order gives the same bits), so every path gives
// the same results. That needs the compiler not to fuse a*b+c into an FMA in
// either version: the top-level CMakeLists.txt builds with -ffp-contract=off.
// Computing empty cells costs more than it saves where few cells of a window
// are occupied (a thin wall); maps built from real scans are dense around the
// endpoints (docs/BOARDS.md has the measurements).
//
// Paths (kBeamScoreIsa names the one built):
//   "sse2"    x86 (x86-64 always has SSE2);
//   "neon"    aarch64 (float64x2_t);
//   "scalar"  everything else, including armhf: ARMv7 NEON has no double
//             lanes, and float lanes would not give the same bits. Also
//             everywhere with the CMake option RBPF_SIMD=OFF.
#pragma once

#include <cstddef>

#include "core/map/grid_map.h"
#include "core/map/scan_points.h"

namespace rbpf {

// The laser pose the beams are scored from.
struct BeamFrame {
  double x = 0.0, y = 0.0;  // position in the world [m]
  double c = 1.0, s = 0.0;  // cos and sin of the heading
};

struct BeamWindow {
  int kernel_size = 1;           // k: the window is (2k+1)² cells
  bool free_cell_check = false;  // see ScanMatcherOptions
};

extern const char* const kBeamScoreIsa;

// The build's path (SIMD where available).
void beam_best_d2(const GridMap& map, const BeamFrame& frame, const BeamWindow& window,
                  const BeamPoint* beams, size_t n, double* out);

// The scalar path, in every build (the build's path where there is no SIMD).
void beam_best_d2_scalar(const GridMap& map, const BeamFrame& frame, const BeamWindow& window,
                         const BeamPoint* beams, size_t n, double* out);

// The reference: one GridMap::cell() lookup per window cell, no fast path.
// Both paths above must give its results bit for bit (beam_score_test).
void beam_best_d2_reference(const GridMap& map, const BeamFrame& frame, const BeamWindow& window,
                            const BeamPoint* beams, size_t n, double* out);

}  // namespace rbpf
