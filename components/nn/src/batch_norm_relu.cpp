// Batch norm + ReLU. Statistics are accumulated in double, serially in row order, so they are
// the same for any thread count.

#include "evrace/nn/batch_norm_relu.hpp"

#include <cmath>
#include <stdexcept>

#include "batch_norm_kernels.hpp"

namespace evrace::nn {

BatchNormReLU::BatchNormReLU(int32_t channels, std::string name)
    : channels_(channels), name_(std::move(name)) {
  if (channels <= 0) {
    throw std::invalid_argument(name_ + ": channel count must be positive, got " +
                                std::to_string(channels));
  }
  gamma_ = Matrix::Ones(1, channels);
  beta_ = Matrix::Zero(1, channels);
  gamma_grad_ = Matrix::Zero(1, channels);
  beta_grad_ = Matrix::Zero(1, channels);
  running_mean_ = Matrix::Zero(1, channels);
  running_var_ = Matrix::Ones(1, channels);
}

std::vector<Parameter> BatchNormReLU::parameters() {
  return {{name_ + ".gamma", &gamma_, &gamma_grad_}, {name_ + ".beta", &beta_, &beta_grad_}};
}

std::vector<Buffer> BatchNormReLU::buffers() {
  return {{name_ + ".running_mean", &running_mean_}, {name_ + ".running_var", &running_var_}};
}

void BatchNormReLU::initialize(Random& /*rng*/) {
  gamma_.setOnes();
  beta_.setZero();
  running_mean_.setZero();
  running_var_.setOnes();
}

Tensor BatchNormReLU::forward(const Tensor& input, const RunOptions& run) {
  const Eigen::Index n = input.values.rows();
  if (input.is_sparse()) {
    require_sparse(input, channels_, name_);
  } else {
    require_dense(input, channels_, name_);
  }
  Eigen::RowVectorXf mean(channels_);
  Eigen::RowVectorXf inv_std(channels_);
  const bool batch_statistics = run.training && n > 0;
  if (batch_statistics) {
    // sum: the mean (batch_norm_kernels.hpp, channel vectors, serial over the rows in double).
    std::vector<double> sum(static_cast<size_t>(channels_), 0.0);
    std::vector<double> squares(static_cast<size_t>(channels_), 0.0);
    detail::batch_norm_moments(input.values.data(), static_cast<size_t>(n),
                               static_cast<size_t>(channels_), sum.data(), squares.data());
    for (int32_t c = 0; c < channels_; ++c) {
      const double biased = squares[c] / static_cast<double>(n);
      const double unbiased = n > 1 ? squares[c] / static_cast<double>(n - 1) : biased;
      mean[c] = static_cast<float>(sum[c]);
      inv_std[c] = static_cast<float>(1.0 / std::sqrt(biased + kEps));
      running_mean_(0, c) = static_cast<float>((1.0 - kMomentum) * running_mean_(0, c) +
                                               kMomentum * sum[c]);
      running_var_(0, c) = static_cast<float>((1.0 - kMomentum) * running_var_(0, c) +
                                              kMomentum * unbiased);
    }
  } else {
    for (int32_t c = 0; c < channels_; ++c) {
      mean[c] = running_mean_(0, c);
      inv_std[c] = static_cast<float>(1.0 / std::sqrt(static_cast<double>(running_var_(0, c)) + kEps));
    }
  }
  Tensor out;
  out.sites = input.sites;
  out.channels = input.channels;
  out.rows = input.rows;
  out.cols = input.cols;
  if (!run.record) {
    // Inference: one pass, one allocation (the same float operations, in the same order, as the
    // recording path below).
    out.values = ((((input.values.rowwise() - mean).array().rowwise() * inv_std.array()).rowwise() *
                   gamma_.row(0).array())
                      .rowwise() +
                  beta_.row(0).array())
                     .max(0.0F)
                     .matrix();
    return out;
  }
  Matrix normalised = (input.values.rowwise() - mean).array().rowwise() * inv_std.array();
  out.values = ((normalised.array().rowwise() * gamma_.row(0).array()).rowwise() +
                beta_.row(0).array())
                   .max(0.0F)
                   .matrix();
  saved_.push_back({out, std::move(normalised), inv_std, batch_statistics});
  return out;
}

Tensor BatchNormReLU::backward(const Tensor& grad_output, const RunOptions& /*run*/) {
  if (saved_.empty()) {
    throw std::logic_error(name_ + ": backward without a recorded forward");
  }
  Saved saved = std::move(saved_.back());
  saved_.pop_back();
  require_same_shape(grad_output, saved.output, name_);
  const Eigen::Index n = grad_output.values.rows();
  const auto C = static_cast<size_t>(channels_);
  // The sums and the input gradient in channel vectors (batch_norm_kernels.hpp): the same bits
  // as scalar loops, every sum serial in row order, in double.
  const detail::BatchNormBackward block{grad_output.values.data(), saved.output.values.data(),
                                        saved.normalised.data(), static_cast<size_t>(n), C};
  std::vector<double> sums(2 * C, 0.0);
  double* sum_g = sums.data();
  double* sum_g_xhat = sums.data() + C;
  detail::batch_norm_sums(block, sum_g, sum_g_xhat);
  std::vector<double> scales(C);
  double* scale = scales.data();
  for (size_t c = 0; c < C; ++c) {
    beta_grad_(0, static_cast<Eigen::Index>(c)) += static_cast<float>(sum_g[c]);
    gamma_grad_(0, static_cast<Eigen::Index>(c)) += static_cast<float>(sum_g_xhat[c]);
    scale[c] = static_cast<double>(gamma_(0, static_cast<Eigen::Index>(c))) *
               saved.inv_std[static_cast<Eigen::Index>(c)];
  }
  Tensor grad_in = empty_like(saved.output);  // the kernel writes every value
  detail::batch_norm_grad_input(block, saved.batch_statistics, sum_g, sum_g_xhat, scale,
                                grad_in.values.data());
  return grad_in;
}

}  // namespace evrace::nn
