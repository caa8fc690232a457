#include "core/matching/beam_score.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <limits>

#include "core/map/tile_window.h"

// RBPF_SIMD (set by src/core/CMakeLists.txt) is 0 to force the scalar path.
#ifndef RBPF_SIMD
#define RBPF_SIMD 1
#endif
#if RBPF_SIMD && defined(__SSE2__)
#include <emmintrin.h>
#define RBPF_BEAM_SSE2 1
#elif RBPF_SIMD && defined(__ARM_NEON) && defined(__aarch64__)
#include <arm_neon.h>
#define RBPF_BEAM_NEON 1
#endif

namespace rbpf {
namespace {

constexpr double kNone = std::numeric_limits<double>::infinity();
using tile_window::kMask;
using tile_window::TileCache;
using tile_window::Window3;
using tile_window::window3;
using tile_window::window_in_tile;

// What every beam of one call shares.
struct Search {
  const GridMap& map;
  BeamFrame f;
  BeamWindow w;
  double delta;      // cell size [m]
  double inv_delta;  // 1 / delta, as GridMap::world_to_cell has it
  double unit;       // metres per fixed-point unit of a cell mean
  GridMap::TileLookup tiles;
};

Search search_of(const GridMap& map, const BeamFrame& f, const BeamWindow& w) {
  return {map, f, w, map.delta_m(), 1.0 / map.delta_m(), map.mean_unit_m(), map.tile_lookup()};
}

// The window search for a beam whose endpoint (ex, ey) is in cell (ix, iy),
// one GridMap::cell() per cell: the plainest form of the rule, which every
// other path must equal bit for bit.
double search_cells(const Search& q, const BeamPoint& b, double ex, double ey, int ix, int iy) {
  const GridMap& map = q.map;
  const int k = q.w.kernel_size;
  int fdx = 0, fdy = 0;
  if (q.w.free_cell_check) {
    const double c = q.f.c, s = q.f.s;
    fdx = map.world_to_cell(q.f.x + c * b.fx - s * b.fy) - ix;
    fdy = map.world_to_cell(q.f.y + s * b.fx + c * b.fy) - iy;
  }
  double best = kNone;
  for (int dy = -k; dy <= k; ++dy) {
    for (int dx = -k; dx <= k; ++dx) {
      const MapCell& cell = map.cell(ix + dx, iy + dy);
      if (cell.hits == 0) continue;
      if (q.w.free_cell_check && map.cell(ix + dx + fdx, iy + dy + fdy).hits != 0) continue;
      const double mx = (ix + dx) * q.delta + cell.mean_x * q.unit - ex;
      const double my = (iy + dy) * q.delta + cell.mean_y * q.unit - ey;
      best = std::min(best, mx * mx + my * my);
    }
  }
  return best;
}

// The nearest occupied cell's d² in the (2k+1)² window of cell (ix, iy),
// whose centre cell is `centre` and whose rows are `stride` cells apart.
inline double window_min(const Search& q, const MapCell* centre, int stride, int k, double ex,
                         double ey, int ix, int iy) {
  double best = kNone;
  for (int dy = -k; dy <= k; ++dy) {
    const MapCell* row = centre + dy * stride;
    for (int dx = -k; dx <= k; ++dx) {
      if (row[dx].hits == 0) continue;
      const double mx = (ix + dx) * q.delta + row[dx].mean_x * q.unit - ex;
      const double my = (iy + dy) * q.delta + row[dx].mean_y * q.unit - ey;
      best = std::min(best, mx * mx + my * my);
    }
  }
  return best;
}

// window_min for kernel_size 1, the window read through window3. (The cell
// centres are computed per occupied cell: once per beam costs more on armhf,
// most windows having few occupied cells; docs/BOARDS.md.)
inline double window3_min(const Search& q, const Window3& w, double ex, double ey, int ix, int iy) {
  double best = kNone;
  for (int r = 0; r < 3; ++r) {
    const MapCell* row = w.rows[r];
    for (int c = 0; c < 3; ++c) {
      if (row[c].hits == 0) continue;
      const double mx = (ix + c - 1) * q.delta + row[c].mean_x * q.unit - ex;
      const double my = (iy + r - 1) * q.delta + row[c].mean_y * q.unit - ey;
      best = std::min(best, mx * mx + my * my);
    }
  }
  return best;
}

// The default window's search (kernel_size 1, no free-cell check).
inline double search3(const Search& q, TileCache& cache, double ex, double ey, int ix, int iy) {
  MapCell g[9];
  const Window3 w = window3(q.tiles, cache, ix, iy, g);
  return window3_min(q, w, ex, ey, ix, iy);
}

// The window search for a beam whose endpoint (ex, ey) is in cell (ix, iy),
// for windows other than the default one (search3).
inline double search(const Search& q, const BeamPoint& b, double ex, double ey, int ix, int iy) {
  const int k = q.w.kernel_size;
  const int lx = ix & kMask, ly = iy & kMask;
  if (!q.w.free_cell_check && window_in_tile(lx, ly, k)) {  // a larger window inside one tile
    const GridMap::Tile* t = q.map.tile_of(ix, iy);
    if (!t) return kNone;
    return window_min(q, t->cells + (ly << GridMap::kTileBits) + lx, GridMap::kTileSize, k, ex, ey,
                      ix, iy);
  }
  return search_cells(q, b, ex, ey, ix, iy);
}

// The endpoint of beam b in the world.
inline void endpoint(const Search& q, const BeamPoint& b, double& x, double& y) {
  x = q.f.x + q.f.c * b.x - q.f.s * b.y;
  y = q.f.y + q.f.s * b.x + q.f.c * b.y;
}

// The window searches as objects, so that scalar_all inlines them.
constexpr auto kSearch = [](const Search& q, TileCache&, const BeamPoint& b, double ex,
                            double ey, int ix, int iy) { return search(q, b, ex, ey, ix, iy); };
constexpr auto kSearch3 = [](const Search& q, TileCache& cache, const BeamPoint&, double ex,
                             double ey, int ix, int iy) { return search3(q, cache, ex, ey, ix, iy); };
constexpr auto kSearchCells = [](const Search& q, TileCache&, const BeamPoint& b, double ex,
                                 double ey, int ix, int iy) {
  return search_cells(q, b, ex, ey, ix, iy);
};

// Each beam's endpoint, then its window with `window_search` (kSearch,
// kSearch3 or kSearchCells), one beam at a time: without vector lanes there is nothing
// to stage in blocks (on armhf, staging cost instructions; docs/BOARDS.md).
// `q` must be a local of the caller's (not reachable through `out`), so that
// the frame, the cell size and the tile index stay in registers instead of
// being reloaded after every store of a result.
template <typename WindowSearch>
void scalar_all(const Search& q, const BeamPoint* beams, size_t n, double* out,
                WindowSearch window_search) {
  TileCache cache;
  for (size_t i = 0; i < n; ++i) {
    double x, y;
    endpoint(q, beams[i], x, y);
    out[i] = window_search(q, cache, beams[i], x, y, q.map.world_to_cell(x),
                           q.map.world_to_cell(y));
  }
}

// The scalar path: the default window's search chosen once, not per beam.
void scalar_beams(const Search& q, const BeamPoint* beams, size_t n, double* out) {
  if (q.w.kernel_size == 1 && !q.w.free_cell_check) scalar_all(q, beams, n, out, kSearch3);
  else scalar_all(q, beams, n, out, kSearch);
}

#if RBPF_BEAM_SSE2 || RBPF_BEAM_NEON
constexpr size_t kBlock = 64;  // beams per block: the endpoints of a block stay in L1

// Endpoints and their cells for beams [0, m), scalar.
void endpoints_scalar(const Search& q, const BeamPoint* b, size_t m, double* ex, double* ey,
                      int* ix, int* iy) {
  for (size_t i = 0; i < m; ++i) {
    endpoint(q, b[i], ex[i], ey[i]);
    ix[i] = q.map.world_to_cell(ex[i]);
    iy[i] = q.map.world_to_cell(ey[i]);
  }
}

// Two-lane double vectors, one beam per lane.
#if RBPF_BEAM_SSE2
using V = __m128d;
inline V splat(double a) { return _mm_set1_pd(a); }
inline V lanes(double a, double b) { return _mm_setr_pd(a, b); }
inline V lanes(int a, int b) { return _mm_cvtepi32_pd(_mm_setr_epi32(a, b, 0, 0)); }
inline V add(V a, V b) { return _mm_add_pd(a, b); }
inline V sub(V a, V b) { return _mm_sub_pd(a, b); }
inline V mul(V a, V b) { return _mm_mul_pd(a, b); }
inline void store(double* p, V a) { _mm_storeu_pd(p, a); }
// GridMap::world_to_cell's floor of v: truncate, then subtract 1 where that
// rounded up (same as its scalar code for |v| < 2^31).
inline void floor_lanes(V v, int* out) {
  const __m128i t = _mm_cvttpd_epi32(v);
  const __m128i up = _mm_castpd_si128(_mm_cmplt_pd(v, _mm_cvtepi32_pd(t)));  // 64-bit all ones
  const __m128i i = _mm_add_epi32(t, _mm_shuffle_epi32(up, _MM_SHUFFLE(3, 3, 2, 0)));
  _mm_storel_epi64(reinterpret_cast<__m128i*>(out), i);  // lanes 0 and 1
}
// The means of cells a (lane 0) and b (lane 1) in fixed-point units, and a
// mask of the lanes whose cell is empty (hits == 0).
inline void cell_lanes(const MapCell& a, const MapCell& b, V& mean_x, V& mean_y, V& empty) {
  int32_t am, bm, ah, bh;  // (mean_x, mean_y) and (mean_y, hits), 16 bits each
  std::memcpy(&am, &a.mean_x, 4);
  std::memcpy(&bm, &b.mean_x, 4);
  std::memcpy(&ah, &a.mean_y, 4);
  std::memcpy(&bh, &b.mean_y, 4);
  const __m128i xy = _mm_unpacklo_epi16(_mm_cvtsi32_si128(am), _mm_cvtsi32_si128(bm));
  const __m128i m32 = _mm_srai_epi32(_mm_unpacklo_epi16(xy, xy), 16);  // ax bx ay by
  mean_x = _mm_cvtepi32_pd(m32);
  mean_y = _mm_cvtepi32_pd(_mm_shuffle_epi32(m32, _MM_SHUFFLE(3, 2, 3, 2)));
  const __m128i hits =
      _mm_srli_epi32(_mm_unpacklo_epi32(_mm_cvtsi32_si128(ah), _mm_cvtsi32_si128(bh)), 16);
  empty = _mm_castsi128_pd(_mm_shuffle_epi32(_mm_cmpeq_epi32(hits, _mm_setzero_si128()),
                                             _MM_SHUFFLE(1, 1, 0, 0)));
}
// min(best, d2) in the lanes not in `empty`. d2 >= +0, so max(d2, +0) = d2
// and max(d2, inf) = inf.
inline V min_occupied(V best, V d2, V empty) {
  return _mm_min_pd(best, _mm_max_pd(d2, _mm_and_pd(empty, _mm_set1_pd(kNone))));
}
#else
using V = float64x2_t;
inline V splat(double a) { return vdupq_n_f64(a); }
inline V lanes(double a, double b) { return vcombine_f64(vdup_n_f64(a), vdup_n_f64(b)); }
inline V lanes(int a, int b) { return lanes(static_cast<double>(a), static_cast<double>(b)); }
inline V add(V a, V b) { return vaddq_f64(a, b); }
inline V sub(V a, V b) { return vsubq_f64(a, b); }
inline V mul(V a, V b) { return vmulq_f64(a, b); }
inline void store(double* p, V a) { vst1q_f64(p, a); }
inline void floor_lanes(V v, int* out) {  // as the SSE2 one, in int64 lanes
  const int64x2_t t = vcvtq_s64_f64(v);  // truncates toward zero
  const int64x2_t i = vaddq_s64(t, vreinterpretq_s64_u64(vcltq_f64(v, vcvtq_f64_s64(t))));
  vst1_s32(out, vmovn_s64(i));
}
inline void cell_lanes(const MapCell& a, const MapCell& b, V& mean_x, V& mean_y, V& empty) {
  mean_x = lanes(int{a.mean_x}, int{b.mean_x});
  mean_y = lanes(int{a.mean_y}, int{b.mean_y});
  empty = vreinterpretq_f64_u64(vceqzq_u64(vcombine_u64(vdup_n_u64(a.hits), vdup_n_u64(b.hits))));
}
inline V min_occupied(V best, V d2, V empty) {
  return vminq_f64(best, vbslq_f64(vreinterpretq_u64_f64(empty), vdupq_n_f64(kNone), d2));
}
#endif

// endpoints_scalar, two beams at a time.
void endpoints_lanes(const Search& q, const BeamPoint* b, size_t m, double* ex, double* ey,
                     int* ix, int* iy) {
  const V fx = splat(q.f.x), fy = splat(q.f.y), c = splat(q.f.c), s = splat(q.f.s);
  const V inv_delta = splat(q.inv_delta), half = splat(0.5);
  size_t i = 0;
  for (; i + 2 <= m; i += 2) {
    const V bx = lanes(b[i].x, b[i + 1].x), by = lanes(b[i].y, b[i + 1].y);
    const V vx = sub(add(fx, mul(c, bx)), mul(s, by));
    const V vy = add(add(fy, mul(s, bx)), mul(c, by));
    store(ex + i, vx);
    store(ey + i, vy);
    floor_lanes(add(mul(vx, inv_delta), half), ix + i);
    floor_lanes(add(mul(vy, inv_delta), half), iy + i);
  }
  if (i < m) endpoints_scalar(q, b + i, m - i, ex + i, ey + i, ix + i, iy + i);
}

// search() for kernel_size 1 for beams i (lane 0) and j (lane 1) of a block,
// their windows read through window3 (wi, wj): every cell's d² is computed
// and the empty ones masked, no branches.
void window_pair(const Search& q, const double* ex, const double* ey, const int* ix,
                 const int* iy, size_t i, size_t j, Window3 wi, Window3 wj, double* out) {
  const V e_x = lanes(ex[i], ex[j]), e_y = lanes(ey[i], ey[j]);
  const V delta = splat(q.delta), unit = splat(q.unit);
  V cx[3], cy[3];  // the cell centres (ix + d) δ and (iy + d) δ
  for (int d = -1; d <= 1; ++d) {
    cx[d + 1] = mul(lanes(ix[i] + d, ix[j] + d), delta);
    cy[d + 1] = mul(lanes(iy[i] + d, iy[j] + d), delta);
  }
  V best = splat(kNone);
  for (int dy = -1; dy <= 1; ++dy) {
    const MapCell* ri = wi.rows[dy + 1] + 1;
    const MapCell* rj = wj.rows[dy + 1] + 1;
    for (int dx = -1; dx <= 1; ++dx) {
      V mean_x, mean_y, empty;
      cell_lanes(ri[dx], rj[dx], mean_x, mean_y, empty);
      const V mx = sub(add(cx[dx + 1], mul(mean_x, unit)), e_x);
      const V my = sub(add(cy[dy + 1], mul(mean_y, unit)), e_y);
      best = min_occupied(best, add(mul(mx, mx), mul(my, my)), empty);
    }
  }
  double d2[2];
  store(d2, best);
  out[i] = d2[0];
  out[j] = d2[1];
}

// Endpoints two at a time; then, for kernel_size 1 without the free-cell
// check, every beam's window through window3 and the beams in pairs
// (window_pair); other windows with search().
void lanes_all(const Search& q, const BeamPoint* beams, size_t n, double* out) {
  const bool pairs = q.w.kernel_size == 1 && !q.w.free_cell_check;
  double ex[kBlock], ey[kBlock];
  int ix[kBlock], iy[kBlock];
  Window3 win[kBlock];
  MapCell gathered[kBlock][9];  // the copies of windows across tile borders
  const GridMap::TileLookup tiles = q.tiles;
  TileCache cache;
  for (size_t i0 = 0; i0 < n; i0 += kBlock) {
    const BeamPoint* b = beams + i0;
    double* o = out + i0;
    const size_t m = std::min(kBlock, n - i0);
    endpoints_lanes(q, b, m, ex, ey, ix, iy);
    if (!pairs) {
      for (size_t i = 0; i < m; ++i) o[i] = search(q, b[i], ex[i], ey[i], ix[i], iy[i]);
      continue;
    }
    for (size_t i = 0; i < m; ++i) win[i] = window3(tiles, cache, ix[i], iy[i], gathered[i]);
    size_t i = 0;
    for (; i + 2 <= m; i += 2) window_pair(q, ex, ey, ix, iy, i, i + 1, win[i], win[i + 1], o);
    if (i < m) window_pair(q, ex, ey, ix, iy, i, i, win[i], win[i], o);
  }
}
#endif

}  // namespace

#if RBPF_BEAM_SSE2
const char* const kBeamScoreIsa = "sse2";
#elif RBPF_BEAM_NEON
const char* const kBeamScoreIsa = "neon";
#else
const char* const kBeamScoreIsa = "scalar";
#endif

void beam_best_d2(const GridMap& map, const BeamFrame& frame, const BeamWindow& window,
                  const BeamPoint* beams, size_t n, double* out) {
#if RBPF_BEAM_SSE2 || RBPF_BEAM_NEON
  const Search q = search_of(map, frame, window);
  lanes_all(q, beams, n, out);
#else
  const Search q = search_of(map, frame, window);
  scalar_beams(q, beams, n, out);
#endif
}

void beam_best_d2_scalar(const GridMap& map, const BeamFrame& frame, const BeamWindow& window,
                         const BeamPoint* beams, size_t n, double* out) {
  const Search q = search_of(map, frame, window);
  scalar_beams(q, beams, n, out);
}

void beam_best_d2_reference(const GridMap& map, const BeamFrame& frame, const BeamWindow& window,
                            const BeamPoint* beams, size_t n, double* out) {
  const Search q = search_of(map, frame, window);
  scalar_all(q, beams, n, out, kSearchCells);
}

}  // namespace rbpf
