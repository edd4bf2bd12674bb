// The AVX-512 row-pointer GEMMs (row_gemm.hpp): the same sums as the AVX2 ones, element by
// element (zero, then one FMA per kk in order, then one add into C), so both give identical
// bits; only the register block differs. 32 zmm registers: 12 rows x 32 columns (24
// accumulators, 2 weight vectors, 1 broadcast) for the forward, 6 x 64 (24 accumulators) for
// the weight gradient, whose rows are few (Cin) and whose pair loop is long. A width of 8
// (n % 16 == 8) runs in the low half of a masked zmm: the masked lanes are never stored.

#include <immintrin.h>

#include "row_gemm.hpp"

namespace evrace::nn::detail {

namespace {

constexpr __mmask16 kAll = 0xFFFF;
constexpr __mmask16 kLow8 = 0x00FF;

// R rows x V vectors of 16 columns from `col`; the last vector covers `mask`'s lanes only.
template <int R, int V>
__attribute__((target("avx512f"), always_inline)) inline void block(int64_t k, const float* const* a,
                                                                    const float* b, int64_t ldb, float* const* c,
                                                                    int64_t col, __mmask16 mask) {
  __m512 acc[R][V];
#pragma GCC unroll 12
  for (int r = 0; r < R; ++r)
#pragma GCC unroll 4
    for (int v = 0; v < V; ++v) acc[r][v] = _mm512_setzero_ps();
  const float* bp = b + col;
  for (int64_t kk = 0; kk < k; ++kk) {
    __m512 bv[V];
#pragma GCC unroll 4
    for (int v = 0; v < V; ++v) {
      bv[v] = v + 1 < V ? _mm512_loadu_ps(bp + kk * ldb + 16 * v)
                        : _mm512_maskz_loadu_ps(mask, bp + kk * ldb + 16 * v);
    }
#pragma GCC unroll 12
    for (int r = 0; r < R; ++r) {
      const __m512 av = _mm512_set1_ps(a[r][kk]);
#pragma GCC unroll 4
      for (int v = 0; v < V; ++v) acc[r][v] = _mm512_fmadd_ps(av, bv[v], acc[r][v]);
    }
  }
#pragma GCC unroll 12
  for (int r = 0; r < R; ++r)
#pragma GCC unroll 4
    for (int v = 0; v < V; ++v) {
      float* cp = c[r] + col + 16 * v;
      const __mmask16 m = v + 1 < V ? kAll : mask;
      _mm512_mask_storeu_ps(cp, m, _mm512_add_ps(_mm512_maskz_loadu_ps(m, cp), acc[r][v]));
    }
}

template <int V>
__attribute__((target("avx512f"))) void column_panel(int64_t m, int64_t k, const float* const* a, const float* b,
                                                     int64_t ldb, float* const* c, int64_t col, __mmask16 mask) {
  constexpr int kRows = V == 1 ? 12 : (V == 2 ? 12 : 6);
  int64_t j = 0;
  for (; j + kRows <= m; j += kRows) block<kRows, V>(k, a + j, b, ldb, c + j, col, mask);
  // Tails: at most kRows - 1 rows, in blocks of 4, 2, 1 (fewer instantiations).
  for (; j + 4 <= m; j += 4) block<4, V>(k, a + j, b, ldb, c + j, col, mask);
  for (; j + 2 <= m; j += 2) block<2, V>(k, a + j, b, ldb, c + j, col, mask);
  for (; j < m; ++j) block<1, V>(k, a + j, b, ldb, c + j, col, mask);
}

template <int R, int V>
__attribute__((target("avx512f"), always_inline)) inline void block_at(int64_t pairs, const float* const* a,
                                                                       int64_t i0, const float* const* b,
                                                                       int64_t col, float* c, int64_t ldc,
                                                                       __mmask16 mask) {
  __m512 acc[R][V];
#pragma GCC unroll 6
  for (int r = 0; r < R; ++r)
#pragma GCC unroll 4
    for (int v = 0; v < V; ++v) acc[r][v] = _mm512_setzero_ps();
  for (int64_t j = 0; j < pairs; ++j) {
    __m512 bv[V];
#pragma GCC unroll 4
    for (int v = 0; v < V; ++v) {
      bv[v] = v + 1 < V ? _mm512_loadu_ps(b[j] + col + 16 * v) : _mm512_maskz_loadu_ps(mask, b[j] + col + 16 * v);
    }
    const float* aj = a[j] + i0;
#pragma GCC unroll 6
    for (int r = 0; r < R; ++r) {
      const __m512 av = _mm512_set1_ps(aj[r]);
#pragma GCC unroll 4
      for (int v = 0; v < V; ++v) acc[r][v] = _mm512_fmadd_ps(av, bv[v], acc[r][v]);
    }
  }
#pragma GCC unroll 6
  for (int r = 0; r < R; ++r)
#pragma GCC unroll 4
    for (int v = 0; v < V; ++v) {
      float* cp = c + (i0 + r) * ldc + col + 16 * v;
      const __mmask16 m = v + 1 < V ? kAll : mask;
      _mm512_mask_storeu_ps(cp, m, _mm512_add_ps(_mm512_maskz_loadu_ps(m, cp), acc[r][v]));
    }
}

template <int V>
__attribute__((target("avx512f"))) void column_panel_at(int64_t pairs, int64_t m, const float* const* a,
                                                        const float* const* b, float* c, int64_t ldc, int64_t col,
                                                        __mmask16 mask) {
  constexpr int kRows = V >= 3 ? 6 : 12;  // at most 24 accumulators
  int64_t i = 0;
  for (; i + kRows <= m; i += kRows) block_at<kRows, V>(pairs, a, i, b, col, c, ldc, mask);
  for (; i + 4 <= m; i += 4) block_at<4, V>(pairs, a, i, b, col, c, ldc, mask);
  for (; i + 2 <= m; i += 2) block_at<2, V>(pairs, a, i, b, col, c, ldc, mask);
  for (; i < m; ++i) block_at<1, V>(pairs, a, i, b, col, c, ldc, mask);
}

}  // namespace

__attribute__((target("avx512f"))) void row_gemm_avx512(int64_t m, int64_t k, int64_t n, const float* const* a_rows,
                                                        const float* b, int64_t ldb, float* const* c_rows) {
  int64_t col = 0;
  for (; col + 32 <= n; col += 32) column_panel<2>(m, k, a_rows, b, ldb, c_rows, col, kAll);
  if (n - col == 16) column_panel<1>(m, k, a_rows, b, ldb, c_rows, col, kAll);
  if (n - col == 24) column_panel<2>(m, k, a_rows, b, ldb, c_rows, col, kLow8);
  if (n - col == 8) column_panel<1>(m, k, a_rows, b, ldb, c_rows, col, kLow8);
}

__attribute__((target("avx512f"))) void row_gemm_at_avx512(int64_t pairs, int64_t m, int64_t n,
                                                           const float* const* a_rows, const float* const* b_rows,
                                                           float* c, int64_t ldc) {
  int64_t col = 0;
  for (; col + 64 <= n; col += 64) column_panel_at<4>(pairs, m, a_rows, b_rows, c, ldc, col, kAll);
  const int64_t rest = n - col;  // 0, 8, ..., 56
  if (rest == 0) return;
  const int vectors = static_cast<int>((rest + 15) / 16);
  const __mmask16 mask = rest % 16 == 0 ? kAll : kLow8;
  switch (vectors) {
    case 1: column_panel_at<1>(pairs, m, a_rows, b_rows, c, ldc, col, mask); break;
    case 2: column_panel_at<2>(pairs, m, a_rows, b_rows, c, ldc, col, mask); break;
    case 3: column_panel_at<3>(pairs, m, a_rows, b_rows, c, ldc, col, mask); break;
    default: column_panel_at<4>(pairs, m, a_rows, b_rows, c, ldc, col, mask); break;
  }
}

}  // namespace evrace::nn::detail
