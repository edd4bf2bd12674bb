// Dense batch norm + ReLU: a reshape around BatchNormReLU.

#include "evrace/nn/dense_batch_norm_relu.hpp"

#include <stdexcept>

namespace evrace::nn {

Matrix channel_major_to_rows(const Matrix& values, int32_t channels, int32_t plane) {
  Matrix rows(values.rows() * plane, channels);
  for (Eigen::Index b = 0; b < values.rows(); ++b)
    for (int32_t c = 0; c < channels; ++c)
      for (int32_t p = 0; p < plane; ++p) rows(b * plane + p, c) = values(b, int64_t{c} * plane + p);
  return rows;
}

Matrix rows_to_channel_major(const Matrix& rows, int32_t batch, int32_t channels, int32_t plane) {
  Matrix values(batch, int64_t{channels} * plane);
  for (int32_t b = 0; b < batch; ++b)
    for (int32_t c = 0; c < channels; ++c)
      for (int32_t p = 0; p < plane; ++p) values(b, int64_t{c} * plane + p) = rows(int64_t{b} * plane + p, c);
  return values;
}

DenseBatchNormReLU::DenseBatchNormReLU(int32_t channels, std::string name)
    : inner_(channels, std::move(name)) {}

Tensor DenseBatchNormReLU::forward(const Tensor& input, const RunOptions& run) {
  if (input.is_sparse()) {
    throw std::invalid_argument(inner_.name() + ": expects a dense map, got a sparse tensor");
  }
  if (input.channels != inner_.channels()) {
    throw std::invalid_argument(inner_.name() + ": expects " + std::to_string(inner_.channels()) +
                                " channels, got " + std::to_string(input.channels));
  }
  require_dense(input, int64_t{input.channels} * input.rows * input.cols, inner_.name());
  const int32_t plane = input.rows * input.cols;
  const auto batch = static_cast<int32_t>(input.values.rows());
  Tensor flat;
  flat.values = channel_major_to_rows(input.values, input.channels, plane);
  flat.channels = input.channels;
  flat.rows = 1;
  flat.cols = 1;
  Tensor y = inner_.forward(flat, run);
  if (run.record) shapes_.push_back({batch, input.rows, input.cols});
  Tensor out;
  out.values = rows_to_channel_major(y.values, batch, input.channels, plane);
  out.channels = input.channels;
  out.rows = input.rows;
  out.cols = input.cols;
  return out;
}

Tensor DenseBatchNormReLU::backward(const Tensor& grad_output, const RunOptions& run) {
  if (shapes_.empty()) throw std::logic_error(inner_.name() + ": backward without a recorded forward");
  const Shape s = shapes_.back();
  shapes_.pop_back();
  const int32_t plane = s.rows * s.cols;
  if (grad_output.is_sparse() || grad_output.rows != s.rows || grad_output.cols != s.cols ||
      grad_output.values.rows() != s.batch || grad_output.channels != inner_.channels()) {
    throw std::invalid_argument(inner_.name() + ": gradient shape differs from the forward output");
  }
  Tensor flat;
  flat.values = channel_major_to_rows(grad_output.values, inner_.channels(), plane);
  flat.channels = inner_.channels();
  flat.rows = 1;
  flat.cols = 1;
  const Tensor g = inner_.backward(flat, run);
  Tensor out;
  out.values = rows_to_channel_major(g.values, s.batch, inner_.channels(), plane);
  out.channels = inner_.channels();
  out.rows = s.rows;
  out.cols = s.cols;
  return out;
}

}  // namespace evrace::nn
