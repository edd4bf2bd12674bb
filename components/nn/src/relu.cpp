// Elementwise ReLU; backward from the saved output.

#include "evrace/nn/relu.hpp"

#include <stdexcept>

namespace evrace::nn {

Tensor ReLU::forward(const Tensor& input, const RunOptions& run) {
  Tensor out = zeros_like(input);
  out.values = (input.values.array().max(0.0F)).matrix();
  if (run.record) {
    saved_.push_back(out);
  }
  return out;
}

Tensor ReLU::backward(const Tensor& grad_output, const RunOptions& /*run*/) {
  if (saved_.empty()) {
    throw std::logic_error(name_ + ": backward without a recorded forward");
  }
  Tensor out = std::move(saved_.back());
  saved_.pop_back();
  require_same_shape(grad_output, out, name_);
  const Matrix& y = out.values;
  const Matrix& g = grad_output.values;
  out.values = ((y.array() > 0.0F).select(g, 0.0F)).matrix();
  return out;
}

}  // namespace evrace::nn
