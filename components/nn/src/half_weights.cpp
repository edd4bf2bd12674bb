// HalfWeights: panel-major half copy of a weight matrix and its F16C/FMA product.

#include "evrace/nn/half_weights.hpp"

#include <immintrin.h>

#include <algorithm>
#include <cstring>

#include "evrace/nn/half.hpp"

namespace evrace::nn {

namespace {

int64_t padded(int64_t width) { return (width + 7) / 8 * 8; }

// acc[i] (8 columns each) = sum over kk of x[kk] * panel[kk][8i .. 8i+8), kk in order.
template <int N>
__attribute__((target("avx2,fma,f16c"))) void panel_product(int64_t k, const float* x, const uint16_t* panel,
                                                             float* out) {
  __m256 acc[N];
  for (int i = 0; i < N; ++i) acc[i] = _mm256_setzero_ps();
  for (int64_t kk = 0; kk < k; ++kk) {
    const __m256 xv = _mm256_set1_ps(x[kk]);
    const uint16_t* row = panel + kk * 8 * N;
    for (int i = 0; i < N; ++i) {
      const __m256 w = _mm256_cvtph_ps(_mm_loadu_si128(reinterpret_cast<const __m128i*>(row + 8 * i)));
      acc[i] = _mm256_fmadd_ps(xv, w, acc[i]);
    }
  }
  for (int i = 0; i < N; ++i) _mm256_storeu_ps(out + 8 * i, acc[i]);
}

using PanelProduct = void (*)(int64_t, const float*, const uint16_t*, float*);
constexpr PanelProduct kProducts[] = {panel_product<1>, panel_product<2>, panel_product<3>, panel_product<4>,
                                      panel_product<5>, panel_product<6>, panel_product<7>, panel_product<8>};
static_assert(HalfWeights::kPanel == 64, "kProducts covers panels of up to 8 x 8 columns");

}  // namespace

bool half_weights_supported() {
  return __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma") && __builtin_cpu_supports("f16c");
}

std::optional<HalfWeights> HalfWeights::exact_copy(const Matrix& w) {
  HalfWeights h;
  h.k_ = w.rows();
  h.n_ = w.cols();
  h.panels_.reserve(static_cast<size_t>(h.k_ * padded(h.n_)));
  for (int64_t c0 = 0; c0 < h.n_; c0 += kPanel) {
    const int64_t width = std::min(kPanel, h.n_ - c0);
    for (int64_t kk = 0; kk < h.k_; ++kk) {
      for (int64_t c = 0; c < padded(width); ++c) {
        const float v = c < width ? w(kk, c0 + c) : 0.0F;
        const uint16_t bits = float_to_half(v);
        // Bitwise comparison: -0.0 and NaNs must survive too, not just compare equal.
        const float back = half_to_float(bits);
        if (std::memcmp(&back, &v, sizeof v) != 0) return std::nullopt;
        h.panels_.push_back(bits);
      }
    }
  }
  return h;
}

void HalfWeights::multiply(const Matrix& x, Matrix& y, ThreadPool* pool) const {
  const int64_t panels = (n_ + kPanel - 1) / kPanel;
  y.resize(x.rows(), n_);
  parallel_for(pool, static_cast<int>(panels), [&](int p) {
    const int64_t c0 = p * kPanel;
    const int64_t width = std::min(kPanel, n_ - c0);
    const uint16_t* panel = panels_.data() + c0 * k_;  // earlier panels are all kPanel wide
    alignas(32) float out[kPanel];
    for (Eigen::Index j = 0; j < x.rows(); ++j) {
      kProducts[padded(width) / 8 - 1](k_, x.row(j).data(), panel, out);
      std::copy(out, out + width, &y(j, c0));
    }
  });
}

}  // namespace evrace::nn
