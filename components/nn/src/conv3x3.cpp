// Rulebook convolution layer: shape checks, parameters, saved inputs.

#include "evrace/nn/conv3x3.hpp"

#include <cmath>
#include <stdexcept>

#include "rulebook_conv.hpp"

namespace evrace::nn {

Conv3x3::Conv3x3(int32_t in_channels, int32_t out_channels, bool bias, std::string name)
    : in_channels_(in_channels), out_channels_(out_channels), has_bias_(bias),
      name_(std::move(name)) {
  if (in_channels <= 0 || out_channels <= 0) {
    throw std::invalid_argument(name_ + ": channel counts must be positive, got " +
                                std::to_string(in_channels) + " -> " +
                                std::to_string(out_channels));
  }
  weight_ = Matrix::Zero(int64_t{kKernelOffsets} * in_channels, out_channels);
  weight_grad_ = Matrix::Zero(weight_.rows(), weight_.cols());
  if (has_bias_) {
    bias_ = Matrix::Zero(1, out_channels);
    bias_grad_ = Matrix::Zero(1, out_channels);
  }
}

std::vector<Parameter> Conv3x3::parameters() {
  std::vector<Parameter> p{{name_ + ".weight", &weight_, &weight_grad_}};
  if (has_bias_) {
    p.push_back({name_ + ".bias", &bias_, &bias_grad_});
  }
  return p;
}

void Conv3x3::initialize(Random& rng) {
  fill_normal(weight_, rng, std::sqrt(2.0 / (9.0 * in_channels_)));
  if (has_bias_) {
    bias_.setZero();
  }
}

Tensor Conv3x3::forward(const Tensor& input, const RunOptions& run) {
  require_sparse(input, in_channels_, name_);
  ActiveSetPtr output_sites;
  const Rulebook& rules = rules_for(*input.sites, output_sites);
  Matrix out;
  detail::rulebook_conv_forward(rules, input.values, weight_, has_bias_ ? &bias_ : nullptr, out,
                                run.pool);
  if (run.record) {
    saved_.push_back({input, output_sites});
  }
  return make_sparse(std::move(output_sites), std::move(out));
}

Tensor Conv3x3::backward(const Tensor& grad_output, const RunOptions& run) {
  if (saved_.empty()) {
    throw std::logic_error(name_ + ": backward without a recorded forward");
  }
  Saved saved = std::move(saved_.back());
  saved_.pop_back();
  require_sparse(grad_output, out_channels_, name_ + " (gradient)");
  if (grad_output.sites != saved.output_sites &&
      grad_output.sites->sites() != saved.output_sites->sites()) {
    throw std::invalid_argument(name_ + ": gradient active set differs from the forward output");
  }
  ActiveSetPtr unused;
  const Rulebook& rules = rules_for(*saved.input.sites, unused);
  detail::rulebook_conv_backward_weight(rules, saved.input.values, grad_output.values,
                                        weight_grad_, run.pool);
  if (has_bias_) {
    bias_grad_ += grad_output.values.colwise().sum();
  }
  Matrix grad_in;
  detail::rulebook_conv_backward_input(rules, grad_output.values, weight_, grad_in, run.pool);
  return make_sparse(saved.input.sites, std::move(grad_in));
}

}  // namespace evrace::nn
