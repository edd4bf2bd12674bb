// Elementwise Tanh; backward from the saved output.

#include "evrace/nn/tanh.hpp"

#include <stdexcept>

namespace evrace::nn {

Tensor Tanh::forward(const Tensor& input, const RunOptions& run) {
  Tensor out = zeros_like(input);
  out.values = (input.values.array().tanh()).matrix();
  if (run.record) {
    saved_.push_back(out);
  }
  return out;
}

Tensor Tanh::backward(const Tensor& grad_output, const RunOptions& /*run*/) {
  if (saved_.empty()) {
    throw std::logic_error(name_ + ": backward without a recorded forward");
  }
  Tensor out = std::move(saved_.back());
  saved_.pop_back();
  require_same_shape(grad_output, out, name_);
  const Matrix& y = out.values;
  const Matrix& g = grad_output.values;
  out.values = (g.array() * (1.0F - y.array().square())).matrix();
  return out;
}

}  // namespace evrace::nn
