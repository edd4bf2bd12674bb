#include "evrace/nn/elementwise_activation.hpp"

#include <stdexcept>

namespace evrace::nn {

Tensor ElementwiseActivation::forward(const Tensor& input, const RunOptions& run) {
  Tensor out = zeros_like(input);
  out.values = apply(input.values);
  if (run.record) {
    saved_.push_back(out);
  }
  return out;
}

Tensor ElementwiseActivation::backward(const Tensor& grad_output, const RunOptions& /*run*/) {
  if (saved_.empty()) {
    throw std::logic_error(name_ + ": backward without a recorded forward");
  }
  Tensor out = std::move(saved_.back());
  saved_.pop_back();
  require_same_shape(grad_output, out, name_);
  out.values = input_gradient(out.values, grad_output.values);
  return out;
}

}  // namespace evrace::nn
