// Fully connected layer (one GEMM each way).

#include "evrace/nn/linear.hpp"

#include <cmath>
#include <stdexcept>

namespace evrace::nn {

Linear::Linear(int32_t in_features, int32_t out_features, bool bias, std::string name)
    : in_features_(in_features), out_features_(out_features), has_bias_(bias),
      name_(std::move(name)) {
  if (in_features <= 0 || out_features <= 0) {
    throw std::invalid_argument(name_ + ": feature counts must be positive, got " +
                                std::to_string(in_features) + " -> " +
                                std::to_string(out_features));
  }
  weight_ = Matrix::Zero(in_features, out_features);
  weight_grad_ = Matrix::Zero(in_features, out_features);
  if (has_bias_) {
    bias_ = Matrix::Zero(1, out_features);
    bias_grad_ = Matrix::Zero(1, out_features);
  }
}

std::vector<Parameter> Linear::parameters() {
  half_.reset();  // the caller may change the weights through the pointers
  std::vector<Parameter> p{{name_ + ".weight", &weight_, &weight_grad_}};
  if (has_bias_) {
    p.push_back({name_ + ".bias", &bias_, &bias_grad_});
  }
  return p;
}

void Linear::initialize(Random& rng) {
  fill_normal(weight_, rng, std::sqrt(2.0 / in_features_));
  if (has_bias_) {
    bias_.setZero();
  }
}

bool Linear::use_half_weights() {
  half_.reset();
  if (!half_weights_supported()) return false;
  half_ = HalfWeights::exact_copy(weight_);
  return half_.has_value();
}

Tensor Linear::forward(const Tensor& input, const RunOptions& run) {
  require_dense(input, in_features_, name_);
  Matrix out(input.values.rows(), out_features_);
  if (half_ && !run.record && input.values.rows() <= kHalfBatch) {
    half_->multiply(input.values, out, run.pool);
  } else {
    out.noalias() = input.values * weight_;
  }
  if (has_bias_) {
    out.rowwise() += bias_.row(0);
  }
  if (run.record) {
    saved_.push_back(input);
  }
  Tensor t;
  t.values = std::move(out);
  t.channels = out_features_;
  t.rows = 1;
  t.cols = 1;
  return t;
}

Tensor Linear::backward(const Tensor& grad_output, const RunOptions& /*run*/) {
  if (saved_.empty()) {
    throw std::logic_error(name_ + ": backward without a recorded forward");
  }
  Tensor input = std::move(saved_.back());
  saved_.pop_back();
  require_dense(grad_output, out_features_, name_ + " (gradient)");
  if (grad_output.values.rows() != input.values.rows()) {
    throw std::invalid_argument(name_ + ": gradient has " +
                                std::to_string(grad_output.values.rows()) +
                                " samples, forward had " + std::to_string(input.values.rows()));
  }
  weight_grad_.noalias() += input.values.transpose() * grad_output.values;
  if (has_bias_) {
    bias_grad_ += grad_output.values.colwise().sum();
  }
  Tensor grad_in = zeros_like(input);
  grad_in.values.noalias() = grad_output.values * weight_.transpose();
  return grad_in;
}

}  // namespace evrace::nn
