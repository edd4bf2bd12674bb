// Batch norm + ReLU. Statistics are accumulated in double, serially in row order, so they are
// the same for any thread count.

#include "evrace/nn/batch_norm_relu.hpp"

#include <bit>
#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace evrace::nn {

namespace {

// The gradient after the ReLU: zero (+0) where the output was clipped. A bit mask rather than a
// ?: so that it compiles without a branch (the mask is random: a branch mispredicts half the time).
inline float relu_gradient(float grad, float output) {
  const uint32_t keep = output > 0.0F ? 0xffffffffU : 0U;
  return std::bit_cast<float>(std::bit_cast<uint32_t>(grad) & keep);
}

}  // namespace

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
    std::vector<double> sum(static_cast<size_t>(channels_), 0.0);
    for (Eigen::Index r = 0; r < n; ++r) {
      for (int32_t c = 0; c < channels_; ++c) sum[c] += input.values(r, c);
    }
    std::vector<double> squares(static_cast<size_t>(channels_), 0.0);
    for (int32_t c = 0; c < channels_; ++c) sum[c] /= static_cast<double>(n);
    for (Eigen::Index r = 0; r < n; ++r) {
      for (int32_t c = 0; c < channels_; ++c) {
        const double d = input.values(r, c) - sum[c];
        squares[c] += d * d;
      }
    }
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
  // Flat row-major loops over plain pointers (the compiler vectorises them over the channels);
  // each sum still runs serially in row order, in double, so the results do not change.
  const float* __restrict go = grad_output.values.data();
  const float* __restrict y = saved.output.values.data();
  const float* __restrict xh = saved.normalised.data();
  std::vector<double> sums(2 * C, 0.0);
  double* __restrict sum_g = sums.data();
  double* __restrict sum_g_xhat = sums.data() + C;
  for (Eigen::Index r = 0; r < n; ++r) {
    const size_t row = static_cast<size_t>(r) * C;
    for (size_t c = 0; c < C; ++c) {
      const float g = relu_gradient(go[row + c], y[row + c]);
      sum_g[c] += g;
      sum_g_xhat[c] += static_cast<double>(g) * xh[row + c];
    }
  }
  std::vector<double> scales(C);
  double* __restrict scale = scales.data();
  for (size_t c = 0; c < C; ++c) {
    beta_grad_(0, static_cast<Eigen::Index>(c)) += static_cast<float>(sum_g[c]);
    gamma_grad_(0, static_cast<Eigen::Index>(c)) += static_cast<float>(sum_g_xhat[c]);
    scale[c] = static_cast<double>(gamma_(0, static_cast<Eigen::Index>(c))) *
               saved.inv_std[static_cast<Eigen::Index>(c)];
  }
  Tensor grad_in;
  grad_in.sites = saved.output.sites;
  grad_in.channels = saved.output.channels;
  grad_in.rows = saved.output.rows;
  grad_in.cols = saved.output.cols;
  grad_in.values.resize(n, saved.output.values.cols());
  float* __restrict gi = grad_in.values.data();
  const auto dn = static_cast<double>(n);
  for (Eigen::Index r = 0; r < n; ++r) {
    const size_t row = static_cast<size_t>(r) * C;
    if (saved.batch_statistics) {
      // The batch mean and variance depend on every row: subtract their share.
      for (size_t c = 0; c < C; ++c) {
        const float g = relu_gradient(go[row + c], y[row + c]);
        const double d = static_cast<double>(g) -
                         (sum_g[c] + static_cast<double>(xh[row + c]) * sum_g_xhat[c]) / dn;
        gi[row + c] = static_cast<float>(scale[c] * d);
      }
    } else {
      for (size_t c = 0; c < C; ++c) {
        const float g = relu_gradient(go[row + c], y[row + c]);
        gi[row + c] = static_cast<float>(scale[c] * static_cast<double>(g));
      }
    }
  }
  return grad_in;
}

}  // namespace evrace::nn
