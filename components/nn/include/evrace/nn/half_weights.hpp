#pragma once
// A read-only IEEE half copy of a [k x n] float weight matrix, for memory-bound inference
// products: y = x W for a few samples x. At batch 1 the detector's fc1 (8960 x 1024) streams its
// whole 36.7 MB weight per window; the half copy halves that traffic. The copy is made only when
// every weight is exactly a half (a model loaded from an fp16 file), so the product sums exactly
// the same terms as the float weights; only the summation order differs from Eigen's GEMV.
//
// Layout: column panels of kPanel columns (the last one padded to a multiple of 8 with zeros),
// each stored k rows deep and contiguous, so one panel's product streams one block of memory.
// Each output is summed over k in order, with FMA, in a register: results depend on the shapes
// only (bit-identical for any thread count). Needs AVX2 + FMA + F16C (checked at run time by
// half_weights_supported()).
#include <cstdint>
#include <optional>
#include <vector>

#include "evrace/nn/tensor.hpp"
#include "evrace/nn/thread_pool.hpp"

namespace evrace::nn {

class HalfWeights {
 public:
  static constexpr int64_t kPanel = 64;
  // The half copy of `w`, or nullopt when some weight is not exactly representable as a half
  // (the product would then differ from the float one by more than summation order).
  static std::optional<HalfWeights> exact_copy(const Matrix& w);
  int64_t rows() const { return k_; }
  int64_t cols() const { return n_; }
  // y [m x n] = x [m x k] * W (y is overwritten); tasks are column panels.
  void multiply(const Matrix& x, Matrix& y, ThreadPool* pool) const;

 private:
  int64_t k_ = 0;
  int64_t n_ = 0;
  std::vector<uint16_t> panels_;
};

// True when the CPU has AVX2, FMA and F16C.
bool half_weights_supported();

}  // namespace evrace::nn
