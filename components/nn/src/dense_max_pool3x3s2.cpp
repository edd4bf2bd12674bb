// Dense 3x3/2 max pooling with a saved argmax for backward.

#include "evrace/nn/dense_max_pool3x3s2.hpp"

#include <stdexcept>

namespace evrace::nn {

Tensor DenseMaxPool3x3s2::forward(const Tensor& input, const RunOptions& run) {
  if (input.is_sparse()) throw std::invalid_argument(name_ + ": expects a dense map, got a sparse tensor");
  if (input.rows < 3 || input.cols < 3) {
    throw std::invalid_argument(name_ + ": plane " + std::to_string(input.rows) + " x " +
                                std::to_string(input.cols) + " is smaller than the 3 x 3 window");
  }
  require_dense(input, int64_t{input.channels} * input.rows * input.cols, name_);
  const int32_t out_rows = (input.rows - 3) / 2 + 1, out_cols = (input.cols - 3) / 2 + 1;
  const int64_t in_plane = int64_t{input.rows} * input.cols, out_plane = int64_t{out_rows} * out_cols;
  const Eigen::Index batch = input.values.rows();
  Matrix out(batch, input.channels * out_plane);
  IndexMatrix argmax(batch, input.channels * out_plane);
  parallel_for(run.pool, static_cast<int>(batch), [&](int b) {
    for (int32_t ch = 0; ch < input.channels; ++ch) {
      const float* x = input.values.data() + (b * int64_t{input.channels} + ch) * in_plane;
      for (int32_t orow = 0; orow < out_rows; ++orow) {
        for (int32_t ocol = 0; ocol < out_cols; ++ocol) {
          int32_t best = 2 * orow * input.cols + 2 * ocol;
          for (int k = 1; k < 9; ++k) {
            const int32_t p = (2 * orow + k / 3) * input.cols + 2 * ocol + k % 3;
            if (x[p] > x[best]) best = p;  // strict: ties keep the first offset
          }
          const int64_t o = ch * out_plane + int64_t{orow} * out_cols + ocol;
          out(b, o) = x[best];
          argmax(b, o) = best;
        }
      }
    }
  });
  if (run.record) saved_.push_back({input.channels, input.rows, input.cols, argmax});
  Tensor t;
  t.values = std::move(out);
  t.channels = input.channels;
  t.rows = out_rows;
  t.cols = out_cols;
  return t;
}

Tensor DenseMaxPool3x3s2::backward(const Tensor& grad_output, const RunOptions& /*run*/) {
  if (saved_.empty()) throw std::logic_error(name_ + ": backward without a recorded forward");
  Saved saved = std::move(saved_.back());
  saved_.pop_back();
  if (grad_output.is_sparse() || grad_output.values.rows() != saved.argmax.rows() ||
      grad_output.values.cols() != saved.argmax.cols()) {
    throw std::invalid_argument(name_ + ": gradient shape differs from the forward output");
  }
  const int64_t in_plane = int64_t{saved.rows} * saved.cols;
  const int64_t out_plane = saved.argmax.cols() / saved.channels;
  Tensor grad;
  grad.values = Matrix::Zero(saved.argmax.rows(), saved.channels * in_plane);
  grad.channels = saved.channels;
  grad.rows = saved.rows;
  grad.cols = saved.cols;
  // Serial: overlapping windows can share a max.
  for (Eigen::Index b = 0; b < saved.argmax.rows(); ++b)
    for (int32_t ch = 0; ch < saved.channels; ++ch)
      for (int64_t o = 0; o < out_plane; ++o) {
        const int64_t j = ch * out_plane + o;
        grad.values(b, ch * in_plane + saved.argmax(b, j)) += grad_output.values(b, j);
      }
  return grad;
}

}  // namespace evrace::nn
