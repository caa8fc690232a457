#include "core/matching/beam_score_f32.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "core/map/tile_window.h"

// RBPF_SIMD (set by src/core/CMakeLists.txt) is 0 to force the scalar path.
#ifndef RBPF_SIMD
#define RBPF_SIMD 1
#endif
// ARMv7 only: its NEON flushes subnormals to zero, which the scalar twin
// does too; AArch64's does not (and has double lanes: it keeps double).
#if RBPF_SIMD && defined(__ARM_NEON) && !defined(__aarch64__)
#include <arm_neon.h>
#define RBPF_BEAM_F32_NEON 1
#endif

namespace rbpf {
namespace {

using tile_window::TileCache;
using tile_window::Window3;

constexpr float kNone = std::numeric_limits<float>::infinity();
constexpr float kK = static_cast<float>(MapCell::kMeanScale);  // fixed-point units per cell

// A row of the window is loaded as the three fields of four cells with one
// vld3: they must be three consecutive 16-bit fields in this order.
static_assert(sizeof(MapCell) == 6 && offsetof(MapCell, mean_x) == 0 &&
              offsetof(MapCell, mean_y) == 2 && offsetof(MapCell, hits) == 4);

// ARMv7 NEON's result of a float operation: subnormals flushed to zero.
inline float ftz(float v) { return std::fabs(v) < FLT_MIN ? std::copysign(0.0f, v) : v; }
inline float add(float a, float b) { return ftz(a + b); }
inline float sub(float a, float b) { return ftz(a - b); }
inline float mul(float a, float b) { return ftz(a * b); }
inline float to_float(double v) { return ftz(static_cast<float>(v)); }

// floor(v) for |v| < 2^31: truncate, then 1 less where that rounded up
// (v - t < 0, read from the sign bit: no float compare, which GCC does not
// vectorise for ARMv7 NEON).
inline int32_t floor_to_int(float v) {
  const int32_t t = static_cast<int32_t>(v);
  return t - (std::signbit(sub(v, static_cast<float>(t))) ? 1 : 0);
}

// What every beam of one call shares.
struct Local {
  GridMap::TileLookup tiles;
  BeamFrameF32 f;
};

constexpr size_t kBlock = 8;  // beams whose endpoints are staged at a time (8 counted fewest on armhf)

// A block's endpoints: each beam's cell (in the map's coordinates: o + j) and
// its fraction f = (e - j) K.
struct Endpoints {
  int32_t ix[kBlock], iy[kBlock];
  float fx[kBlock], fy[kBlock];
};

inline void endpoint_scalar(const Local& q, const BeamPointF& b, Endpoints& e, size_t i) {
  const float ex = sub(add(q.f.x, mul(q.f.c, b.x)), mul(q.f.s, b.y));
  const float ey = add(add(q.f.y, mul(q.f.s, b.x)), mul(q.f.c, b.y));
  const int32_t jx = floor_to_int(add(ex, 0.5f)), jy = floor_to_int(add(ey, 0.5f));
  e.ix[i] = q.f.ox + jx;
  e.iy[i] = q.f.oy + jy;
  e.fx[i] = mul(sub(ex, static_cast<float>(jx)), kK);
  e.fy[i] = mul(sub(ey, static_cast<float>(jy)), kK);
}

// dx K for the window's columns (and dy K for its rows); the fourth entry is
// the vector path's ignored fourth cell.
constexpr float kOffset[4] = {-kK, 0.0f, kK, 2.0f * kK};

inline double window_scalar(const Local& q, const Window3& w, float fx, float fy) {
  float best = kNone;
  for (int r = 0; r < 3; ++r) {
    const float ay = sub(kOffset[r], fy);
    for (int c = 0; c < 3; ++c) {
      const MapCell& cell = w.rows[r][c];
      if (cell.hits == 0) continue;
      const float px = add(static_cast<float>(cell.mean_x), sub(kOffset[c], fx));
      const float py = add(static_cast<float>(cell.mean_y), ay);
      best = std::min(best, add(mul(px, px), mul(py, py)));
    }
  }
  return static_cast<double>(mul(best, q.f.uu));
}

#if RBPF_BEAM_F32_NEON
using tile_window::kBits;
using tile_window::kMask;
using tile_window::kNoTile;

// One row of the window, its cells' (mean_x, mean_y, hits) in lanes 0-2
// (lane 3 ignored): the four cells' d², +inf where a cell is empty.
inline float32x4_t row_d2(int16x4x3_t v, float32x4_t ax, float32x4_t ay) {
  const float32x4_t px = vaddq_f32(vcvtq_f32_s32(vmovl_s16(v.val[0])), ax);
  const float32x4_t py = vaddq_f32(vcvtq_f32_s32(vmovl_s16(v.val[1])), ay);
  const float32x4_t d2 = vaddq_f32(vmulq_f32(px, px), vmulq_f32(py, py));
  const uint32x4_t empty = vreinterpretq_u32_s32(
      vmovl_s16(vreinterpret_s16_u16(vceq_s16(v.val[2], vdup_n_s16(0)))));  // 16 -> 32 bit mask
  return vbslq_f32(empty, vdupq_n_f32(kNone), d2);
}

inline int16x4x3_t load_cells(const MapCell* first) {  // four consecutive cells' fields
  return vld3_s16(reinterpret_cast<const int16_t*>(first));
}

// window_scalar, the three cells of a row in three lanes of one vector.
inline double window_neon(const Local& q, int16x4x3_t row0, int16x4x3_t row1, int16x4x3_t row2,
                          float fx, float fy) {
  const float32x4_t offset = vld1q_f32(kOffset);
  const float32x4_t ax = vsubq_f32(offset, vdupq_n_f32(fx));
  const float32x4_t ay = vsubq_f32(offset, vdupq_n_f32(fy));
  const float32x2_t ay01 = vget_low_f32(ay), ay23 = vget_high_f32(ay);
  float32x4_t best = row_d2(row0, ax, vdupq_lane_f32(ay01, 0));
  best = vminq_f32(best, row_d2(row1, ax, vdupq_lane_f32(ay01, 1)));
  best = vminq_f32(best, row_d2(row2, ax, vdupq_lane_f32(ay23, 0)));
  const float32x2_t lo = vget_low_f32(best);
  float32x2_t m = vmin_f32(vpmin_f32(lo, lo), vget_high_f32(best));  // lane 0: lanes 0-2's min
  m = vmul_f32(m, vdup_n_f32(q.f.uu));
  return static_cast<double>(vget_lane_f32(m, 0));
}

// lanes (a, b) shifted by k: a's lanes k..3, then b's 0..k-1.
template <int k>
inline int16x4x3_t shifted(int16x4x3_t a, int16x4x3_t b) {
  int16x4x3_t v;
  for (int f = 0; f < 3; ++f) v.val[f] = vext_s16(a.val[f], b.val[f], k);
  return v;
}

inline const MapCell* cells_of(const GridMap::Tile* t) { return (t ? t : &kNoTile)->cells; }

// A row of the window, cells ix - 1 .. ix + 1 in lanes 0-2, loaded in place
// from its tiles' rows: `left` holds ix - 1, `right` ix + 1. kShift 0: the
// four cells from ix - 1; 1 (tile-local ix = 14): the row's last four cells,
// shifted by one (the fourth cell would be past the row's end); 2, 3 (ix at
// the border in x: 15 or 0): the last four of the left row and the first
// four of the right one, shifted together. Every load stays in its tile.
template <int kShift>
inline int16x4x3_t row_cells(const MapCell* left, const MapCell* right, int lx) {
  if (kShift == 0) return load_cells(left + lx - 1);
  const int16x4x3_t a = load_cells(left + kMask - 3);
  if (kShift == 1) return shifted<1>(a, a);
  return shifted<kShift>(a, load_cells(right));
}

template <int kShift>
inline double window_rows(const Local& q, const MapCell* const left[3], const MapCell* const right[3],
                          int lx, float fx, float fy) {
  return window_neon(q, row_cells<kShift>(left[0], right[0], lx),
                     row_cells<kShift>(left[1], right[1], lx),
                     row_cells<kShift>(left[2], right[2], lx), fx, fy);
}

// window_neon where the window is not read in place from one tile (1 beam
// in 4). Its (up to four) tiles: the window's own from `cache`, the others
// looked up once each. Out of line, so that the common case's loop keeps its
// registers.
[[gnu::noinline]] double window_neon_across(const Local& q, TileCache& cache, int ix, int iy,
                                            float fx, float fy) {
  const int lx = ix & kMask, ly = iy & kMask;
  const bool x_lo = lx == 0, x_hi = lx == kMask, y_lo = ly == 0, y_hi = ly == kMask;
  const GridMap::Tile* own = cache(q.tiles, ix, iy);
  const GridMap::Tile* lower_left = x_lo || y_lo ? q.tiles(ix - 1, iy - 1) : own;
  const GridMap::Tile* lower_right =
      !(x_lo || x_hi) ? lower_left : x_hi || y_lo ? q.tiles(ix + 1, iy - 1) : own;
  const GridMap::Tile* upper_left =
      !(y_lo || y_hi) ? lower_left : x_lo || y_hi ? q.tiles(ix - 1, iy + 1) : own;
  const GridMap::Tile* upper_right = !(x_lo || x_hi)   ? upper_left
                                     : !(y_lo || y_hi) ? lower_right
                                     : x_hi || y_hi    ? q.tiles(ix + 1, iy + 1)
                                                       : own;
  const int ty0 = (iy - 1) >> kBits;
  const MapCell* left[3];
  const MapCell* right[3];
  for (int r = 0; r < 3; ++r) {
    const int cy = iy - 1 + r;
    const bool lower = (cy >> kBits) == ty0;
    const int row = (cy & kMask) << kBits;
    left[r] = cells_of(lower ? lower_left : upper_left) + row;
    right[r] = cells_of(lower ? lower_right : upper_right) + row;
  }
  if (x_lo) return window_rows<3>(q, left, right, lx, fx, fy);
  if (x_hi) return window_rows<2>(q, left, right, lx, fx, fy);
  if (lx == kMask - 1) return window_rows<1>(q, left, right, lx, fx, fy);
  return window_rows<0>(q, left, right, lx, fx, fy);
}

// window_neon for the window of cell (ix, iy), in place from one tile where
// beam_f32_window_in_place.
inline double window_neon_at(const Local& q, TileCache& cache, int ix, int iy, float fx, float fy) {
  const int lx = ix & kMask, ly = iy & kMask;
  if (!beam_f32_window_in_place(lx, ly)) return window_neon_across(q, cache, ix, iy, fx, fy);
  const GridMap::Tile* t = cache(q.tiles, ix, iy);
  const MapCell* first = cells_of(t) + ((ly - 1) << kBits) + lx - 1;
  constexpr int kRow = GridMap::kTileSize;
  return window_neon(q, load_cells(first), load_cells(first + kRow), load_cells(first + 2 * kRow),
                     fx, fy);
}

// Beams [i, i + 4)'s endpoints (endpoint_scalar, one beam per lane).
inline void endpoints_neon(const Local& q, const BeamPointF* b, Endpoints& e, size_t i) {
  const float32x4x2_t v = vld2q_f32(&b[i].x);  // x and y of the four beams
  const float32x4_t c = vdupq_n_f32(q.f.c), s = vdupq_n_f32(q.f.s), half = vdupq_n_f32(0.5f);
  const float32x4_t ex =
      vsubq_f32(vaddq_f32(vdupq_n_f32(q.f.x), vmulq_f32(c, v.val[0])), vmulq_f32(s, v.val[1]));
  const float32x4_t ey =
      vaddq_f32(vaddq_f32(vdupq_n_f32(q.f.y), vmulq_f32(s, v.val[0])), vmulq_f32(c, v.val[1]));
  const auto floor4 = [](float32x4_t a) {
    const int32x4_t t = vcvtq_s32_f32(a);  // truncates toward zero
    const int32x4_t up = vshrq_n_s32(vreinterpretq_s32_f32(vsubq_f32(a, vcvtq_f32_s32(t))), 31);
    return vaddq_s32(t, up);  // up: -1 where a - t < 0
  };
  const int32x4_t jx = floor4(vaddq_f32(ex, half)), jy = floor4(vaddq_f32(ey, half));
  const float32x4_t k = vdupq_n_f32(kK);
  vst1q_s32(e.ix + i, vaddq_s32(jx, vdupq_n_s32(q.f.ox)));
  vst1q_s32(e.iy + i, vaddq_s32(jy, vdupq_n_s32(q.f.oy)));
  vst1q_f32(e.fx + i, vmulq_f32(vsubq_f32(ex, vcvtq_f32_s32(jx)), k));
  vst1q_f32(e.fy + i, vmulq_f32(vsubq_f32(ey, vcvtq_f32_s32(jy)), k));
}
#endif

// Each block's endpoints, then each beam's window (staged: the two loops'
// constants do not fit in the registers together).
template <bool kNeon>
void search_all(const GridMap& map, const BeamFrameF32& frame, const BeamPointF* beams, size_t n,
                double* out) {
  const Local q{map.tile_lookup(), frame};
  TileCache cache;
  MapCell gathered[9];
  Endpoints e;
  for (size_t i0 = 0; i0 < n; i0 += kBlock) {
    const BeamPointF* b = beams + i0;
    double* o = out + i0;
    const size_t m = std::min(kBlock, n - i0);
    size_t i = 0;
#if RBPF_BEAM_F32_NEON
    if (kNeon)
      for (; i + 4 <= m; i += 4) endpoints_neon(q, b, e, i);
#endif
    for (; i < m; ++i) endpoint_scalar(q, b[i], e, i);
#if RBPF_BEAM_F32_NEON
    if (kNeon) {
      for (i = 0; i < m; ++i) o[i] = window_neon_at(q, cache, e.ix[i], e.iy[i], e.fx[i], e.fy[i]);
      continue;
    }
#endif
    for (i = 0; i < m; ++i) {
      const Window3 w = tile_window::window3(q.tiles, cache, e.ix[i], e.iy[i], gathered);
      o[i] = window_scalar(q, w, e.fx[i], e.fy[i]);
    }
  }
}

}  // namespace

#if RBPF_BEAM_F32_NEON
const char* const kBeamScoreF32Isa = "neon";
const bool kMatchInSinglePrecision = true;
#else
const char* const kBeamScoreF32Isa = "scalar";
const bool kMatchInSinglePrecision = false;
#endif

void beams_in_cells(const BeamPoint* beams, size_t n, double delta_m, BeamPointF* out) {
  const double inv_delta = 1.0 / delta_m;
  for (size_t i = 0; i < n; ++i) out[i] = {to_float(beams[i].x * inv_delta), to_float(beams[i].y * inv_delta)};
}

BeamFrameF32 beam_frame_f32(const GridMap& map, const BeamFrame& f) {
  const int ox = map.world_to_cell(f.x), oy = map.world_to_cell(f.y);
  const double inv_delta = 1.0 / map.delta_m(), u = map.mean_unit_m();
  return {ox,
          oy,
          to_float(f.x * inv_delta - ox),
          to_float(f.y * inv_delta - oy),
          to_float(f.c),
          to_float(f.s),
          to_float(u * u)};
}

void beam_best_d2_f32(const GridMap& map, const BeamFrameF32& frame, const BeamPointF* beams,
                      size_t n, double* out) {
  search_all<true>(map, frame, beams, n, out);
}

void beam_best_d2_f32_scalar(const GridMap& map, const BeamFrameF32& frame, const BeamPointF* beams,
                             size_t n, double* out) {
  search_all<false>(map, frame, beams, n, out);
}

}  // namespace rbpf
