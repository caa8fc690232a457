// Beam score search in single precision: the rule of core/beam_score.h (the
// squared distance from each beam's endpoint to the nearest occupied cell
// mean in the 3x3 window around its cell) for the default window
// (kernel_size 1, no free-cell check), in float, four beams per vector.
//
// Why: ARMv7 NEON has no double lanes, so the armhf build's double search is
// scalar VFP; in float it takes four beams per instruction (issue #18). The
// armhf build's ScanMatcher uses it (kMatchInSinglePrecision); other builds
// keep double.
//
// Precision independent of where the robot is: everything is computed in a
// local frame whose origin is the centre of the laser's cell (o_x, o_y),
//     x' = (x - o_x δ) in double, then rounded to float (|x'| <= δ / 2),
//     e' = x' + c bx - s by (float, left to right), cell j = floor(e'/δ + 1/2),
//     d² = ((j + d) δ + mean u - e')² + (...)²  (float),
// and the map is read at cell o + j. A float has 24 bits: in the world frame
// it would be 1 m coarse at 1e7 m (the odometry limit); here it is ~1e-8 m
// for a 50 m beam. Results differ from the double search by float rounding
// (~1e-7 relative), and a beam within ~1e-7 m of a cell border may take the
// neighbouring cell: the same map scored in double and float differs there.
//
// beam_best_d2_f32 (the build's vector path: "neon" on ARM with RBPF_SIMD,
// "sse" on x86, else scalar) and beam_best_d2_f32_scalar give the same bits:
// each lane does the same IEEE float operations in the same order (no FMA:
// -ffp-contract=off), the local frame's origin is flushed below FLT_MIN
// (ARMv7 NEON flushes subnormals, the VFP does not), and the nearest cell is
// a min of numbers >= +0 (any order, any masking, the same bits).
#pragma once

#include <cstddef>

#include "core/beam_score.h"
#include "core/grid_map.h"
#include "core/scan_points.h"

namespace rbpf {

extern const char* const kBeamScoreF32Isa;

// The armhf build (32-bit ARM) matches in float; every other in double.
#if defined(__arm__) && !defined(__aarch64__)
inline constexpr bool kMatchInSinglePrecision = true;
#else
inline constexpr bool kMatchInSinglePrecision = false;
#endif

// The windows the float search covers; others take the double search.
inline bool beam_f32_covers(const BeamWindow& w) { return w.kernel_size == 1 && !w.free_cell_check; }

// out[i] = d² [m²] for beams [0, n), +inf where no cell of the window is
// occupied. Requires beam_f32_covers(window).
void beam_best_d2_f32(const GridMap& map, const BeamFrame& frame, const BeamPoint* beams, size_t n,
                      float* out);
void beam_best_d2_f32_scalar(const GridMap& map, const BeamFrame& frame, const BeamPoint* beams,
                             size_t n, float* out);

}  // namespace rbpf
