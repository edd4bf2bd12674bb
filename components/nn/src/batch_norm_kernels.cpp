#include "batch_norm_kernels.hpp"

#include <bit>
#include <cstdint>
#include <cstring>

#include "evrace/nn/kernels.hpp"

// 32-byte vectors never cross a function boundary: the templates are always inlined.
#pragma GCC diagnostic ignored "-Wpsabi"

namespace evrace::nn::detail {

namespace {

// The gradient after the ReLU: zero (+0) where the output was clipped, by a bit mask (no branch).
inline float relu_gradient(float grad, float output) {
  const uint32_t keep = output > 0.0F ? 0xffffffffU : 0U;
  return std::bit_cast<float>(std::bit_cast<uint32_t>(grad) & keep);
}

template <int N>
struct Vec {
  typedef float F __attribute__((vector_size(4 * N)));
  typedef int32_t I __attribute__((vector_size(4 * N)));
  typedef double D __attribute__((vector_size(8 * N)));
};

template <class T, class E>
[[gnu::always_inline]] inline T load(const E* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
template <class T, class E>
[[gnu::always_inline]] inline void store(E* p, const T& v) {
  std::memcpy(p, &v, sizeof v);
}

// N channels of the gradient after the ReLU, as doubles.
template <int N>
[[gnu::always_inline]] inline typename Vec<N>::D relu_gradient_n(const float* go, const float* y) {
  using F = typename Vec<N>::F;
  using I = typename Vec<N>::I;
  const I keep = load<F>(y) > 0.0F;  // all ones / zero per lane
  const F g = std::bit_cast<F>(std::bit_cast<I>(load<F>(go)) & keep);
  return __builtin_convertvector(g, typename Vec<N>::D);
}

template <int N>
[[gnu::always_inline]] inline void moments_n(const float* x, size_t rows, size_t C, double* mean,
                                             double* squares) {
  using D = typename Vec<N>::D;
  using F = typename Vec<N>::F;
  for (size_t r = 0; r < rows; ++r) {
    size_t c = 0;
    for (; c + N <= C; c += N) {
      store(mean + c, load<D>(mean + c) + __builtin_convertvector(load<F>(x + r * C + c), D));
    }
    for (; c < C; ++c) mean[c] += x[r * C + c];
  }
  for (size_t c = 0; c < C; ++c) mean[c] /= static_cast<double>(rows);
  for (size_t r = 0; r < rows; ++r) {
    size_t c = 0;
    for (; c + N <= C; c += N) {
      const D d = __builtin_convertvector(load<F>(x + r * C + c), D) - load<D>(mean + c);
      store(squares + c, load<D>(squares + c) + d * d);
    }
    for (; c < C; ++c) {
      const double d = x[r * C + c] - mean[c];
      squares[c] += d * d;
    }
  }
}

template <int N>
[[gnu::always_inline]] inline void sums_n(const BatchNormBackward& b, double* sum_g, double* sum_g_xhat) {
  using D = typename Vec<N>::D;
  using F = typename Vec<N>::F;
  const size_t C = b.channels;
  for (size_t r = 0; r < b.rows; ++r) {
    const size_t row = r * C;
    size_t c = 0;
    for (; c + N <= C; c += N) {
      const D g = relu_gradient_n<N>(b.grad_output + row + c, b.output + row + c);
      const D x = __builtin_convertvector(load<F>(b.normalised + row + c), D);
      store(sum_g + c, load<D>(sum_g + c) + g);
      store(sum_g_xhat + c, load<D>(sum_g_xhat + c) + g * x);
    }
    for (; c < C; ++c) {
      const float g = relu_gradient(b.grad_output[row + c], b.output[row + c]);
      sum_g[c] += g;
      sum_g_xhat[c] += static_cast<double>(g) * b.normalised[row + c];
    }
  }
}

template <int N>
[[gnu::always_inline]] inline void grad_input_n(const BatchNormBackward& b, bool batch_statistics,
                                                const double* sum_g, const double* sum_g_xhat,
                                                const double* scale, float* grad_in) {
  using D = typename Vec<N>::D;
  using F = typename Vec<N>::F;
  const size_t C = b.channels;
  const auto dn = static_cast<double>(b.rows);
  for (size_t r = 0; r < b.rows; ++r) {
    const size_t row = r * C;
    size_t c = 0;
    for (; c + N <= C; c += N) {
      D d = relu_gradient_n<N>(b.grad_output + row + c, b.output + row + c);
      if (batch_statistics) {
        // The batch mean and variance depend on every row: subtract their share.
        const D x = __builtin_convertvector(load<F>(b.normalised + row + c), D);
        d = d - (load<D>(sum_g + c) + x * load<D>(sum_g_xhat + c)) / dn;
      }
      store(grad_in + row + c, __builtin_convertvector(load<D>(scale + c) * d, F));
    }
    for (; c < C; ++c) {
      double d = relu_gradient(b.grad_output[row + c], b.output[row + c]);
      if (batch_statistics) {
        d = d - (sum_g[c] + static_cast<double>(b.normalised[row + c]) * sum_g_xhat[c]) / dn;
      }
      grad_in[row + c] = static_cast<float>(scale[c] * d);
    }
  }
}

#if defined(__x86_64__)
__attribute__((target("avx2"))) void moments_avx2(const float* x, size_t rows, size_t C, double* mean,
                                                  double* squares) {
  moments_n<4>(x, rows, C, mean, squares);
}
__attribute__((target("avx2"))) void sums_avx2(const BatchNormBackward& b, double* sum_g, double* sum_g_xhat) {
  sums_n<4>(b, sum_g, sum_g_xhat);
}
__attribute__((target("avx2"))) void grad_input_avx2(const BatchNormBackward& b, bool batch_statistics,
                                                     const double* sum_g, const double* sum_g_xhat,
                                                     const double* scale, float* grad_in) {
  grad_input_n<4>(b, batch_statistics, sum_g, sum_g_xhat, scale, grad_in);
}
#endif

bool wide() {
#if defined(__x86_64__)
  return active_kernel_set() != KernelSet::kPortable;  // the AVX2 and AVX-512 sets both have AVX2
#else
  return false;
#endif
}

}  // namespace

void batch_norm_moments(const float* x, size_t rows, size_t channels, double* mean, double* squares) {
#if defined(__x86_64__)
  if (wide()) return moments_avx2(x, rows, channels, mean, squares);
#endif
  moments_n<2>(x, rows, channels, mean, squares);
}

void batch_norm_sums(const BatchNormBackward& b, double* sum_g, double* sum_g_xhat) {
#if defined(__x86_64__)
  if (wide()) return sums_avx2(b, sum_g, sum_g_xhat);
#endif
  sums_n<2>(b, sum_g, sum_g_xhat);
}

void batch_norm_grad_input(const BatchNormBackward& b, bool batch_statistics, const double* sum_g,
                           const double* sum_g_xhat, const double* scale, float* grad_in) {
#if defined(__x86_64__)
  if (wide()) return grad_input_avx2(b, batch_statistics, sum_g, sum_g_xhat, scale, grad_in);
#endif
  grad_input_n<2>(b, batch_statistics, sum_g, sum_g_xhat, scale, grad_in);
}

}  // namespace evrace::nn::detail
