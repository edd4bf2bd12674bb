#include "render_kernels.hpp"

#include <bit>
#include <type_traits>

#include "lanes.hpp"

namespace evrace::sim::kernels {

namespace {
// Largest of p[0..n), n > 0 (the lanes' tail and the scalar width).
[[maybe_unused]] float max_scalar(const float* p, size_t n) {
  float r = p[0];
  for (size_t i = 1; i < n; ++i) r = r < p[i] ? p[i] : r;
  return r;
}
}  // namespace

#if defined(EVRACE_SIM_LANES)
namespace {

using namespace lanes;

// odd_fraction (texture.hpp) lane by lane, its branches as selects (equal results).
// Kernels use no lambdas: one that the compiler keeps out of line would be built for the
// baseline ISA and take 32-byte vectors by the wrong ABI inside the AVX2 functions.

// Integral from 0 to a of the 0/1 square wave of period 2 (texture_detail::square_integral).
template <class F>
EVRACE_LANES_INLINE F integral(F a) {
  const F h = lanes::floor(0.5f * a);
  return h + std_max(a - 2.0f * h - 1.0f, splat<F>(0.0f));
}

template <class F>
EVRACE_LANES_INLINE F odd(F c, F w) {
  const F r = c - 2.0f * lanes::floor(0.5f * c);
  const F point = ones<F>(r >= 1.0f);
  const F wd = std_max(w, splat<F>(1e-4f));
  const F hw = 0.5f * wd;
  const F box = (integral(c + hw) - integral(c - hw)) / wd;
  return w < 1e-4f ? point : (w > 4.0f ? splat<F>(0.5f) : box);
}

// QuadForms::hit at N pixel positions.
template <class F>
EVRACE_LANES_INLINE F hit(const QuadForms& f, F x, F y, float max_id) {
  const F w = f.wx * x + f.wy * y + f.w0;
  const F u = f.ux * x + f.uy * y + f.u0;
  const F v = f.vx * x + f.vy * y + f.v0;
  const F id = f.idx * x + f.idy * y + f.id0;
  const auto in_u = (u >= 0.0f) & (u <= f.u_len * w);
  const auto in_v = (v >= 0.0f) & (v <= f.v_len * w);
  const auto in_id = (id > 0.0f) & (id <= max_id);
  return (in_id & in_u & in_v) ? id : splat<F>(0.0f);
}

// Shades of N pixels of a row from x (shade_run_n's loop body).
template <class F>
EVRACE_LANES_INLINE F shade_row(const QuadForms& f, float inv_cell, float dark, float bd, float wy,
                                float uy, float vy, int x) {
  const F px = centres<F>(static_cast<float>(x));
  const F inv = 1.0f / (f.wx * px + wy);
  const F u = (f.ux * px + uy) * inv;
  const F v = (f.vx * px + vy) * inv;
  const F fu = lanes::abs((f.ux - u * f.wx) * inv) + lanes::abs((f.uy - u * f.wy) * inv);
  const F fv = lanes::abs((f.vx - v * f.wx) * inv) + lanes::abs((f.vy - v * f.wy) * inv);
  const F ou = odd(u * inv_cell, fu * inv_cell);
  const F ov = odd(v * inv_cell, fv * inv_cell);
  const F b_share = ou * (1.0f - ov) + ov * (1.0f - ou);
  return dark + bd * b_share;
}

template <int N>
EVRACE_LANES_INLINE int shade_run_n(const QuadForms& f, float inv_cell, float dark, float bright,
                                    float wy, float uy, float vy, int xa, int xb, float* out) {
  using F = typename V<N>::F;
  const float bd = bright - dark;
  int x = xa;
  for (; x + N - 1 <= xb; x += N) store(out + x, shade_row<F>(f, inv_cell, dark, bd, wy, uy, vy, x));
  if (x <= xb) {
    // The tail as one more vector (lanes past xb are computed and dropped): runs are short
    // enough that a scalar tail would cost about as much as the rest.
    const F r = shade_row<F>(f, inv_cell, dark, bd, wy, uy, vy, x);
    for (int k = 0; x + k <= xb; ++k) out[x + k] = r[k];
    x = xb + 1;
  }
  return x;
}

// Visibility of N pixels from x of row y against quad q: `valid` masks the lanes inside the run,
// d and p point at N depths and ids; count gathers minus the hits (mask lanes are -1).
template <int N>
EVRACE_LANES_INLINE void visibility_test(const QuadForms& f, typename V<N>::F y, float max_id,
                                         typename V<N>::S qv, int x, typename V<N>::I valid,
                                         float* d, int16_t* p, typename V<N>::I& count) {
  using F = typename V<N>::F;
  using I = typename V<N>::I;
  using S = typename V<N>::S;
  const F id = hit(f, centres<F>(static_cast<float>(x)), y, max_id);
  count += (id > 0.0f) & valid;
  const F old = load<F>(d);
  const I nearer = (id > old) & valid;
  if (!any(nearer)) return;
  store(d, nearer ? id : old);
  const S m16 = __builtin_convertvector(nearer, S);
  store(p, (m16 & qv) | (~m16 & load<S>(p)));
}

template <int N>
EVRACE_LANES_INLINE int visibility_run_n(const QuadForms& f, float py, float max_id, int xa,
                                         int xb, int16_t q, float* depth, int16_t* ids,
                                         int32_t& drawn) {
  using F = typename V<N>::F;
  using I = typename V<N>::I;
  using S = typename V<N>::S;
  const F y = splat<F>(py);
  const S qv = splat<S>(q);
  I count = splat<I>(0);
  int x = xa;
  for (; x + N - 1 <= xb; x += N) {
    visibility_test<N>(f, y, max_id, qv, x, splat<I>(-1), depth + x, ids + x, count);
  }
  if (x <= xb) {
    // The tail as one more vector through padded copies (the row may end at the buffer's end).
    const int n = xb - x + 1;
    float d[N] = {};
    int16_t p[N] = {};
    I valid;
    for (int k = 0; k < N; ++k) {
      valid[k] = k < n ? -1 : 0;
      if (k < n) {
        d[k] = depth[x + k];
        p[k] = ids[x + k];
      }
    }
    visibility_test<N>(f, y, max_id, qv, x, valid, d, p, count);
    for (int k = 0; k < n; ++k) {
      depth[x + k] = d[k];
      ids[x + k] = p[k];
    }
    x = xb + 1;
  }
  for (int k = 0; k < N; ++k) drawn -= count[k];
  return x;
}

template <int N>
EVRACE_LANES_INLINE int edge_row_n(const int16_t* c, int width, uint8_t* e) {
  // 2N int16 lanes fill the same register as N floats.
  using Q = typename V<N>::S2;
  using B = typename V<N>::B2;
  constexpr int M = 2 * N;
  int x = 1;
  for (; x + M < width; x += M) {
    const Q q = load<Q>(c + x);
    const auto same = (q == load<Q>(c + x - 1)) & (q == load<Q>(c + x + 1)) &
                      (q == load<Q>(c + x - width)) & (q == load<Q>(c + x + width));
    const Q diff = ~same & 1;  // the bool, as 0 / 1
    store(e + x, __builtin_convertvector(diff, B));
  }
  return x;
}

template <int N>
EVRACE_LANES_INLINE int cover_samples_n(const QuadForms* forms, const int* cand, int ncand, int x,
                                        int y, const float* off_x, const float* off_y, int samples,
                                        float max_id, int* cover, int& hits) {
  using F = typename V<N>::F;
  using I = typename V<N>::I;
  using B = typename V<N>::B;  // N = 4 or 8 bytes
  using Bits = std::conditional_t<N == 8, uint64_t, uint32_t>;
  for (int k0 = 0; k0 < samples; k0 += N) {
    // The offsets are padded to 64 values: the last group's lanes past `samples` read padding
    // and are marked -1 below.
    const F px = static_cast<float>(x) + load<F>(off_x + k0);
    const F py = static_cast<float>(y) + load<F>(off_y + k0);
    F best_id = splat<F>(0.0f);
    I best = splat<I>(-1);
    for (int k = 0; k < ncand; ++k) {
      const F id = hit(forms[cand[k]], px, py, max_id);
      const I nearer = id > best_id;
      best_id = nearer ? id : best_id;
      best = nearer ? splat<I>(k) : best;
    }
    I lane;
    for (int l = 0; l < N; ++l) lane[l] = k0 + l;
    best = lane < samples ? best : splat<I>(-1);
    // Per candidate, the lanes it won: a byte compare and a population count (0xff per lane).
    const Bits bytes = std::bit_cast<Bits>(__builtin_convertvector(best, B));
    for (int k = 0; k < ncand; ++k) {
      const Bits won = std::bit_cast<Bits>(std::bit_cast<B>(bytes) == splat<B>(static_cast<int8_t>(k)));
      const int c = std::popcount(won) / 8;
      cover[k] += c;
      hits += c;
    }
  }
  return samples;
}

template <int N>
EVRACE_LANES_INLINE float max_value_n(const float* p, size_t n) {
  using F = typename V<N>::F;
  if (n < static_cast<size_t>(N)) return max_scalar(p, n);
  F m = load<F>(p);
  size_t i = N;
  for (; i + N <= n; i += N) {
    const F v = load<F>(p + i);
    m = m < v ? v : m;
  }
  const float r = max_lane(m);
  const float tail = i < n ? max_scalar(p + i, n - i) : r;
  return r < tail ? tail : r;
}

template <int N>
EVRACE_LANES_INLINE int run_end_n(const int16_t* ids, int x, int width) {
  using Q = typename V<N>::S2;  // 2N ids
  using I = typename V<N>::I;
  constexpr int M = 2 * N;
  const Q q = splat<Q>(ids[x - 1]);
  while (x + M <= width) {
    if (any(std::bit_cast<I>(load<Q>(ids + x) != q))) break;
    x += M;
  }
  return x;
}

#if defined(__x86_64__)
// POPCNT comes with every AVX2 CPU (and is checked with it, simd.cpp).
#define EVRACE_AVX2 __attribute__((target("avx2,popcnt")))
EVRACE_AVX2 int shade_run_8(const QuadForms& f, float inv_cell, float dark, float bright, float wy,
                            float uy, float vy, int xa, int xb, float* out) {
  return shade_run_n<8>(f, inv_cell, dark, bright, wy, uy, vy, xa, xb, out);
}
EVRACE_AVX2 int visibility_run_8(const QuadForms& f, float py, float max_id, int xa, int xb,
                                 int16_t q, float* depth, int16_t* ids, int32_t& drawn) {
  return visibility_run_n<8>(f, py, max_id, xa, xb, q, depth, ids, drawn);
}
EVRACE_AVX2 int edge_row_8(const int16_t* ids, int width, uint8_t* edge) {
  return edge_row_n<8>(ids, width, edge);
}
EVRACE_AVX2 int cover_samples_8(const QuadForms* forms, const int* cand, int ncand, int x, int y,
                                const float* off_x, const float* off_y, int samples, float max_id,
                                int* cover, int& hits) {
  return cover_samples_n<8>(forms, cand, ncand, x, y, off_x, off_y, samples, max_id, cover, hits);
}
EVRACE_AVX2 float max_value_8(const float* p, size_t n) { return max_value_n<8>(p, n); }
EVRACE_AVX2 int run_end_8(const int16_t* ids, int x, int width) { return run_end_n<8>(ids, x, width); }
#undef EVRACE_AVX2
#endif

}  // namespace

int shade_run(int lanes, const QuadForms& f, float inv_cell, float dark, float bright, float wy,
              float uy, float vy, int xa, int xb, float* out) {
#if defined(__x86_64__)
  if (lanes == 8) return shade_run_8(f, inv_cell, dark, bright, wy, uy, vy, xa, xb, out);
#endif
  if (lanes == 4) return shade_run_n<4>(f, inv_cell, dark, bright, wy, uy, vy, xa, xb, out);
  return xa;
}

int visibility_run(int lanes, const QuadForms& f, float py, float max_id, int xa, int xb,
                   int16_t q, float* depth, int16_t* ids, int32_t& drawn) {
#if defined(__x86_64__)
  if (lanes == 8) return visibility_run_8(f, py, max_id, xa, xb, q, depth, ids, drawn);
#endif
  if (lanes == 4) return visibility_run_n<4>(f, py, max_id, xa, xb, q, depth, ids, drawn);
  return xa;
}

int edge_row(int lanes, const int16_t* ids, int width, uint8_t* edge) {
#if defined(__x86_64__)
  if (lanes == 8) return edge_row_8(ids, width, edge);
#endif
  if (lanes == 4) return edge_row_n<4>(ids, width, edge);
  return 1;
}

int cover_samples(int lanes, const QuadForms* forms, const int* cand, int ncand, int x, int y,
                  const float* off_x, const float* off_y, int samples, float max_id, int* cover,
                  int& hits) {
#if defined(__x86_64__)
  if (lanes == 8) {
    return cover_samples_8(forms, cand, ncand, x, y, off_x, off_y, samples, max_id, cover, hits);
  }
#endif
  if (lanes == 4) {
    return cover_samples_n<4>(forms, cand, ncand, x, y, off_x, off_y, samples, max_id, cover, hits);
  }
  return 0;
}

float max_value(int lanes, const float* p, size_t n) {
  if (n == 0) return 0.0f;
#if defined(__x86_64__)
  if (lanes == 8) return max_value_8(p, n);
#endif
  if (lanes == 4) return max_value_n<4>(p, n);
  return max_scalar(p, n);
}

int run_end(int lanes, const int16_t* ids, int x, int width) {
#if defined(__x86_64__)
  if (lanes == 8) return run_end_8(ids, x, width);
#endif
  if (lanes == 4) return run_end_n<4>(ids, x, width);
  return x;
}

void shade_plain4(const QuadForms* const* f, const float* inv_cell, const float* dark,
                  const float* bright, int count, float x, float y, float* out) {
  using F = V<4>::F;
  const auto lane = [&](float QuadForms::*m) {
    F r;
    for (int l = 0; l < 4; ++l) r[l] = f[l < count ? l : 0]->*m;
    return r;
  };
  const auto per = [&](const float* v) {
    F r;
    for (int l = 0; l < 4; ++l) r[l] = v[l < count ? l : 0];
    return r;
  };
  const F wx = lane(&QuadForms::wx), wy = lane(&QuadForms::wy);
  const F ux = lane(&QuadForms::ux), uy = lane(&QuadForms::uy);
  const F vx = lane(&QuadForms::vx), vy = lane(&QuadForms::vy);
  const F inv = 1.0f / (wx * x + wy * y + lane(&QuadForms::w0));
  const F u = (ux * x + uy * y + lane(&QuadForms::u0)) * inv;
  const F v = (vx * x + vy * y + lane(&QuadForms::v0)) * inv;
  const F fu = lanes::abs((ux - u * wx) * inv) + lanes::abs((uy - u * wy) * inv);
  const F fv = lanes::abs((vx - v * wx) * inv) + lanes::abs((vy - v * wy) * inv);
  const F ic = per(inv_cell), d = per(dark), b = per(bright);
  const F ou = odd(u * ic, fu * ic);
  const F ov = odd(v * ic, fv * ic);
  const F b_share = ou * (1.0f - ov) + ov * (1.0f - ou);
  const F r = d + (b - d) * b_share;
  for (int l = 0; l < count; ++l) out[l] = r[l];
}

#else  // no vector extensions: lanes is always 1 and the callers keep their scalar loops

int shade_run(int, const QuadForms&, float, float, float, float, float, float, int xa, int,
              float*) {
  return xa;
}
int visibility_run(int, const QuadForms&, float, float, int xa, int, int16_t, float*, int16_t*,
                   int32_t&) {
  return xa;
}
int edge_row(int, const int16_t*, int, uint8_t*) { return 1; }
float max_value(int, const float* p, size_t n) { return n > 0 ? max_scalar(p, n) : 0.0f; }
int run_end(int, const int16_t*, int x, int) { return x; }
int cover_samples(int, const QuadForms*, const int*, int, int, int, const float*, const float*,
                  int, float, int*, int&) {
  return 0;
}
void shade_plain4(const QuadForms* const*, const float*, const float*, const float*, int, float,
                  float, float*) {}

#endif

}  // namespace evrace::sim::kernels
