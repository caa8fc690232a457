#include "core/beam_score_f32.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "core/tile_window.h"

// RBPF_SIMD (set by src/core/CMakeLists.txt) is 0 to force the scalar path.
#ifndef RBPF_SIMD
#define RBPF_SIMD 1
#endif
#if RBPF_SIMD && defined(__ARM_NEON)
#include <arm_neon.h>
#define RBPF_BEAM_F32_NEON 1
#endif

namespace rbpf {
namespace {

constexpr float kNone = std::numeric_limits<float>::infinity();
constexpr size_t kBlock = 64;  // beams per block, as in beam_score.cpp

// The NEON path loads a cell's three fields into one lane of three vectors
// with one vld3: they must be three consecutive 16-bit fields in this order.
static_assert(sizeof(MapCell) == 6 && offsetof(MapCell, mean_x) == 0 &&
              offsetof(MapCell, mean_y) == 2 && offsetof(MapCell, hits) == 4);

// A double rounded to float, subnormals flushed to zero (as ARMv7 NEON does).
inline float to_float(double v) {
  const float f = static_cast<float>(v);
  return std::fabs(f) < FLT_MIN ? 0.0f : f;
}

// What every beam of one call shares: the local frame (see the header).
struct Local {
  const GridMap& map;
  int ox, oy;      // the origin cell: the laser's
  float x, y;      // the laser in the local frame [m]
  float c, s;      // cos and sin of its heading
  float delta, inv_delta, unit;
};

Local local_of(const GridMap& map, const BeamFrame& f) {
  const int ox = map.world_to_cell(f.x), oy = map.world_to_cell(f.y);
  return {map,
          ox,
          oy,
          to_float(f.x - map.cell_centre(ox)),
          to_float(f.y - map.cell_centre(oy)),
          to_float(f.c),
          to_float(f.s),
          static_cast<float>(map.delta_m()),
          static_cast<float>(1.0 / map.delta_m()),
          static_cast<float>(map.mean_unit_m())};
}

// floor(v) for |v| < 2^31: truncate, then 1 less where that rounded up.
inline int floor_to_int(float v) {
  const int i = static_cast<int>(v);
  return i - (v < static_cast<float>(i));
}

// One block's beams: endpoints in the local frame and their local cells.
struct Endpoints {
  float bx[kBlock], by[kBlock];  // the beams, in float
  float ex[kBlock], ey[kBlock];
  int32_t jx[kBlock], jy[kBlock];
};

void beams_to_float(const BeamPoint* b, size_t m, Endpoints& e) {
  for (size_t i = 0; i < m; ++i) {
    e.bx[i] = to_float(b[i].x);
    e.by[i] = to_float(b[i].y);
  }
}

void endpoints_scalar(const Local& q, size_t i0, size_t m, Endpoints& e) {
  for (size_t i = i0; i < m; ++i) {
    const float x = q.x + q.c * e.bx[i] - q.s * e.by[i];
    const float y = q.y + q.s * e.bx[i] + q.c * e.by[i];
    e.ex[i] = x;
    e.ey[i] = y;
    e.jx[i] = floor_to_int(x * q.inv_delta + 0.5f);
    e.jy[i] = floor_to_int(y * q.inv_delta + 0.5f);
  }
}

// The nearest occupied cell's d² in window `w` of the beam whose endpoint is
// (ex, ey) in local cell (jx, jy).
inline float window_min(const Local& q, tile_window::Window3 w, float ex, float ey, int jx, int jy) {
  float cx[3], cy[3];
  for (int d = -1; d <= 1; ++d) {
    cx[d + 1] = static_cast<float>(jx + d) * q.delta;
    cy[d + 1] = static_cast<float>(jy + d) * q.delta;
  }
  float best = kNone;
  for (int dy = -1; dy <= 1; ++dy) {
    const MapCell* row = w.centre + dy * w.stride;
    for (int dx = -1; dx <= 1; ++dx) {
      if (row[dx].hits == 0) continue;
      const float mx = cx[dx + 1] + static_cast<float>(row[dx].mean_x) * q.unit - ex;
      const float my = cy[dy + 1] + static_cast<float>(row[dx].mean_y) * q.unit - ey;
      best = std::min(best, mx * mx + my * my);
    }
  }
  return best;
}

#if RBPF_BEAM_F32_NEON
// endpoints_scalar, four beams at a time.
void endpoints_neon(const Local& q, size_t m, Endpoints& e) {
  const float32x4_t x = vdupq_n_f32(q.x), y = vdupq_n_f32(q.y), c = vdupq_n_f32(q.c),
                    s = vdupq_n_f32(q.s), inv = vdupq_n_f32(q.inv_delta), half = vdupq_n_f32(0.5f);
  const auto floor4 = [](float32x4_t v) {
    const int32x4_t t = vcvtq_s32_f32(v);  // truncates toward zero
    return vaddq_s32(t, vreinterpretq_s32_u32(vcltq_f32(v, vcvtq_f32_s32(t))));
  };
  size_t i = 0;
  for (; i + 4 <= m; i += 4) {
    const float32x4_t bx = vld1q_f32(e.bx + i), by = vld1q_f32(e.by + i);
    const float32x4_t vx = vsubq_f32(vaddq_f32(x, vmulq_f32(c, bx)), vmulq_f32(s, by));
    const float32x4_t vy = vaddq_f32(vaddq_f32(y, vmulq_f32(s, bx)), vmulq_f32(c, by));
    vst1q_f32(e.ex + i, vx);
    vst1q_f32(e.ey + i, vy);
    vst1q_s32(e.jx + i, floor4(vaddq_f32(vmulq_f32(vx, inv), half)));
    vst1q_s32(e.jy + i, floor4(vaddq_f32(vmulq_f32(vy, inv), half)));
  }
  endpoints_scalar(q, i, m, e);
}

// window_min for beams b[0..3] of a block, one per lane: every cell's d² is
// computed and the empty ones masked, no branches.
void window_min4(const Local& q, const Endpoints& e, const size_t b[4],
                 const tile_window::Window3 w[4], float* out) {
  const float32x4_t ex = {e.ex[b[0]], e.ex[b[1]], e.ex[b[2]], e.ex[b[3]]};
  const float32x4_t ey = {e.ey[b[0]], e.ey[b[1]], e.ey[b[2]], e.ey[b[3]]};
  const int32x4_t jx = {e.jx[b[0]], e.jx[b[1]], e.jx[b[2]], e.jx[b[3]]};
  const int32x4_t jy = {e.jy[b[0]], e.jy[b[1]], e.jy[b[2]], e.jy[b[3]]};
  const float32x4_t delta = vdupq_n_f32(q.delta), unit = vdupq_n_f32(q.unit), none = vdupq_n_f32(kNone);
  float32x4_t cx[3], cy[3];
  for (int d = -1; d <= 1; ++d) {
    cx[d + 1] = vmulq_f32(vcvtq_f32_s32(vaddq_s32(jx, vdupq_n_s32(d))), delta);
    cy[d + 1] = vmulq_f32(vcvtq_f32_s32(vaddq_s32(jy, vdupq_n_s32(d))), delta);
  }
  float32x4_t best = none;
  for (int dy = -1; dy <= 1; ++dy) {
    const int16_t* row[4];
    for (int l = 0; l < 4; ++l)
      row[l] = reinterpret_cast<const int16_t*>(w[l].centre + dy * w[l].stride - 1);
    for (int dx = 0; dx < 3; ++dx) {
      int16x4x3_t v{};  // lanes: mean_x, mean_y, hits of the four cells
      v = vld3_lane_s16(row[0] + 3 * dx, v, 0);
      v = vld3_lane_s16(row[1] + 3 * dx, v, 1);
      v = vld3_lane_s16(row[2] + 3 * dx, v, 2);
      v = vld3_lane_s16(row[3] + 3 * dx, v, 3);
      const float32x4_t mean_x = vcvtq_f32_s32(vmovl_s16(v.val[0]));
      const float32x4_t mean_y = vcvtq_f32_s32(vmovl_s16(v.val[1]));
      const uint16x4_t empty16 = vceq_s16(v.val[2], vdup_n_s16(0));
      const uint32x4_t empty = vreinterpretq_u32_s32(vmovl_s16(vreinterpret_s16_u16(empty16)));
      const float32x4_t mx = vsubq_f32(vaddq_f32(cx[dx], vmulq_f32(mean_x, unit)), ex);
      const float32x4_t my = vsubq_f32(vaddq_f32(cy[dy + 1], vmulq_f32(mean_y, unit)), ey);
      const float32x4_t d2 = vaddq_f32(vmulq_f32(mx, mx), vmulq_f32(my, my));
      best = vminq_f32(best, vbslq_f32(empty, none, d2));
    }
  }
  vst1q_f32(out, best);
}
#endif

template <bool kVector>
void search_all(const GridMap& map, const BeamFrame& frame, const BeamPoint* beams, size_t n,
                float* out) {
  const Local q = local_of(map, frame);
  Endpoints e;
  tile_window::Window3 win[kBlock];
  MapCell gathered[kBlock][9];  // the copies of windows across tile borders
  for (size_t i0 = 0; i0 < n; i0 += kBlock) {
    const size_t m = std::min(kBlock, n - i0);
    float* o = out + i0;
    beams_to_float(beams + i0, m, e);
#if RBPF_BEAM_F32_NEON
    if (kVector) endpoints_neon(q, m, e);
    else endpoints_scalar(q, 0, m, e);
#else
    endpoints_scalar(q, 0, m, e);
#endif
    for (size_t i = 0; i < m; ++i)
      win[i] = tile_window::window3(map, q.ox + e.jx[i], q.oy + e.jy[i], gathered[i]);
#if RBPF_BEAM_F32_NEON
    if (kVector) {
      size_t i = 0;
      for (; i + 4 <= m; i += 4) {
        const size_t b[4] = {i, i + 1, i + 2, i + 3};
        window_min4(q, e, b, win + i, o + i);
      }
      if (i < m) {  // the last 1-3 beams, the last one repeated in the spare lanes
        size_t b[4];
        tile_window::Window3 w[4];
        for (int l = 0; l < 4; ++l) {
          b[l] = std::min(i + static_cast<size_t>(l), m - 1);
          w[l] = win[b[l]];
        }
        float rest[4];
        window_min4(q, e, b, w, rest);
        for (size_t l = 0; i + l < m; ++l) o[i + l] = rest[l];
      }
      continue;
    }
#endif
    for (size_t i = 0; i < m; ++i) o[i] = window_min(q, win[i], e.ex[i], e.ey[i], e.jx[i], e.jy[i]);
  }
}

}  // namespace

#if RBPF_BEAM_F32_NEON
const char* const kBeamScoreF32Isa = "neon";
#else
const char* const kBeamScoreF32Isa = "scalar";
#endif

void beam_best_d2_f32(const GridMap& map, const BeamFrame& frame, const BeamPoint* beams, size_t n,
                      float* out) {
  search_all<true>(map, frame, beams, n, out);
}

void beam_best_d2_f32_scalar(const GridMap& map, const BeamFrame& frame, const BeamPoint* beams,
                             size_t n, float* out) {
  search_all<false>(map, frame, beams, n, out);
}

}  // namespace rbpf
