// The AVX2/FMA row-pointer GEMM and the process-wide kernel switch. Register block: 6 rows x 16
// columns (12 accumulators, 2 weight vectors, 1 broadcast: 15 of the 16 ymm registers); the
// weight panel (k x 16) is reused by every row block before moving to the next columns.

#include "row_gemm.hpp"

#include <immintrin.h>

#include <algorithm>
#include <atomic>

#include "evrace/nn/kernels.hpp"

namespace evrace::nn {

namespace {

bool cpu_has_avx2_fma() {
  __builtin_cpu_init();  // safe to repeat; needed if first called during static initialisation
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
}

bool cpu_has_avx512() { return cpu_has_avx2_fma() && __builtin_cpu_supports("avx512f"); }

std::atomic<int>& level_flag() {
  static std::atomic<int> flag{static_cast<int>(widest_kernel_set())};
  return flag;
}

}  // namespace

KernelSet widest_kernel_set() {
  if (cpu_has_avx512()) return KernelSet::kAvx512;
  return cpu_has_avx2_fma() ? KernelSet::kAvx2 : KernelSet::kPortable;
}

bool kernel_set_supported(KernelSet set) { return static_cast<int>(set) <= static_cast<int>(widest_kernel_set()); }

void set_kernel_set(KernelSet set) {
  const int level = std::min(static_cast<int>(set), static_cast<int>(widest_kernel_set()));
  level_flag().store(std::max(level, 0));
}

KernelSet active_kernel_set() { return static_cast<KernelSet>(level_flag().load(std::memory_order_relaxed)); }

const char* kernel_set_name(KernelSet set) {
  switch (set) {
    case KernelSet::kAvx512: return "avx512";
    case KernelSet::kAvx2: return "avx2";
    default: return "portable";
  }
}

bool vector_kernels_supported() { return cpu_has_avx2_fma(); }
void set_vector_kernels(bool enabled) { set_kernel_set(enabled ? widest_kernel_set() : KernelSet::kPortable); }
bool vector_kernels_active() { return active_kernel_set() != KernelSet::kPortable; }

namespace detail {

namespace {

// R rows (1..6) x 8*V columns (V = 1 or 2) starting at column `col`.
template <int R, int V>
__attribute__((target("avx2,fma"), always_inline)) inline void block(int64_t k, const float* const* a, const float* b,
                                                                     int64_t ldb, float* const* c, int64_t col) {
  __m256 acc[R][V];
#pragma GCC unroll 6
  for (int r = 0; r < R; ++r)
#pragma GCC unroll 2
    for (int v = 0; v < V; ++v) acc[r][v] = _mm256_setzero_ps();
  const float* bp = b + col;
  for (int64_t kk = 0; kk < k; ++kk) {
    __m256 bv[V];
#pragma GCC unroll 2
    for (int v = 0; v < V; ++v) bv[v] = _mm256_loadu_ps(bp + kk * ldb + 8 * v);
#pragma GCC unroll 6
    for (int r = 0; r < R; ++r) {
      const __m256 av = _mm256_broadcast_ss(a[r] + kk);
#pragma GCC unroll 2
      for (int v = 0; v < V; ++v) acc[r][v] = _mm256_fmadd_ps(av, bv[v], acc[r][v]);
    }
  }
#pragma GCC unroll 6
  for (int r = 0; r < R; ++r)
#pragma GCC unroll 2
    for (int v = 0; v < V; ++v) {
      float* cp = c[r] + col + 8 * v;
      _mm256_storeu_ps(cp, _mm256_add_ps(_mm256_loadu_ps(cp), acc[r][v]));
    }
}

template <int V>
__attribute__((target("avx2,fma"))) void column_panel(int64_t m, int64_t k, const float* const* a, const float* b,
                                                      int64_t ldb, float* const* c, int64_t col) {
  int64_t j = 0;
  for (; j + 6 <= m; j += 6) block<6, V>(k, a + j, b, ldb, c + j, col);
  switch (m - j) {
    case 5: block<5, V>(k, a + j, b, ldb, c + j, col); break;
    case 4: block<4, V>(k, a + j, b, ldb, c + j, col); break;
    case 3: block<3, V>(k, a + j, b, ldb, c + j, col); break;
    case 2: block<2, V>(k, a + j, b, ldb, c + j, col); break;
    case 1: block<1, V>(k, a + j, b, ldb, c + j, col); break;
    default: break;
  }
}

// Rows i0 .. i0+R-1 of C, columns col .. col+8V-1, of the A^T B form.
template <int R, int V>
__attribute__((target("avx2,fma"), always_inline)) inline void block_at(int64_t pairs, const float* const* a,
                                                                        int64_t i0, const float* const* b,
                                                                        int64_t col, float* c, int64_t ldc) {
  __m256 acc[R][V];
#pragma GCC unroll 6
  for (int r = 0; r < R; ++r)
#pragma GCC unroll 2
    for (int v = 0; v < V; ++v) acc[r][v] = _mm256_setzero_ps();
  for (int64_t j = 0; j < pairs; ++j) {
    __m256 bv[V];
#pragma GCC unroll 2
    for (int v = 0; v < V; ++v) bv[v] = _mm256_loadu_ps(b[j] + col + 8 * v);
    const float* aj = a[j] + i0;
#pragma GCC unroll 6
    for (int r = 0; r < R; ++r) {
      const __m256 av = _mm256_broadcast_ss(aj + r);
#pragma GCC unroll 2
      for (int v = 0; v < V; ++v) acc[r][v] = _mm256_fmadd_ps(av, bv[v], acc[r][v]);
    }
  }
#pragma GCC unroll 6
  for (int r = 0; r < R; ++r)
#pragma GCC unroll 2
    for (int v = 0; v < V; ++v) {
      float* cp = c + (i0 + r) * ldc + col + 8 * v;
      _mm256_storeu_ps(cp, _mm256_add_ps(_mm256_loadu_ps(cp), acc[r][v]));
    }
}

template <int V>
__attribute__((target("avx2,fma"))) void column_panel_at(int64_t pairs, int64_t m, const float* const* a,
                                                         const float* const* b, float* c, int64_t ldc, int64_t col) {
  int64_t i = 0;
  for (; i + 6 <= m; i += 6) block_at<6, V>(pairs, a, i, b, col, c, ldc);
  switch (m - i) {
    case 5: block_at<5, V>(pairs, a, i, b, col, c, ldc); break;
    case 4: block_at<4, V>(pairs, a, i, b, col, c, ldc); break;
    case 3: block_at<3, V>(pairs, a, i, b, col, c, ldc); break;
    case 2: block_at<2, V>(pairs, a, i, b, col, c, ldc); break;
    case 1: block_at<1, V>(pairs, a, i, b, col, c, ldc); break;
    default: break;
  }
}

}  // namespace

__attribute__((target("avx2,fma"))) void row_gemm_at_avx2(int64_t pairs, int64_t m, int64_t n,
                                                          const float* const* a_rows, const float* const* b_rows,
                                                          float* c, int64_t ldc) {
  int64_t col = 0;
  for (; col + 16 <= n; col += 16) column_panel_at<2>(pairs, m, a_rows, b_rows, c, ldc, col);
  if (col < n) column_panel_at<1>(pairs, m, a_rows, b_rows, c, ldc, col);
}

__attribute__((target("avx2,fma"))) void row_gemm_avx2(int64_t m, int64_t k, int64_t n, const float* const* a_rows,
                                                       const float* b, int64_t ldb, float* const* c_rows) {
  int64_t col = 0;
  for (; col + 16 <= n; col += 16) column_panel<2>(m, k, a_rows, b, ldb, c_rows, col);
  if (col < n) column_panel<1>(m, k, a_rows, b, ldb, c_rows, col);  // n % 16 == 8
}

void row_gemm(int64_t m, int64_t k, int64_t n, const float* const* a_rows, const float* b, int64_t ldb,
              float* const* c_rows) {
  if (active_kernel_set() == KernelSet::kAvx512) {
    row_gemm_avx512(m, k, n, a_rows, b, ldb, c_rows);
  } else {
    row_gemm_avx2(m, k, n, a_rows, b, ldb, c_rows);
  }
}

void row_gemm_at(int64_t pairs, int64_t m, int64_t n, const float* const* a_rows, const float* const* b_rows, float* c,
                 int64_t ldc) {
  if (active_kernel_set() == KernelSet::kAvx512) {
    row_gemm_at_avx512(pairs, m, n, a_rows, b_rows, c, ldc);
  } else {
    row_gemm_at_avx2(pairs, m, n, a_rows, b_rows, c, ldc);
  }
}

}  // namespace detail

}  // namespace evrace::nn
