#pragma once
// Batch normalisation followed by ReLU (SPEC.md section 2), per channel over the rows of the
// input (the active sites of the whole batch, or the samples of a dense [batch x C] tensor).
// Training: batch mean and biased variance normalise; running = 0.99*running + 0.01*batch with
// the unbiased variance (the biased one when there is a single row). Evaluation: running stats.
// y = relu((x - mean) / sqrt(var + 1e-4) * gamma + beta); gamma starts at 1, beta at 0.

#include <vector>

#include "evrace/nn/layer.hpp"

namespace evrace::nn {

class BatchNormReLU : public Layer {
 public:
  static constexpr double kEps = 1e-4;
  static constexpr double kMomentum = 0.01;

  explicit BatchNormReLU(int32_t channels, std::string name = "batch_norm_relu");

  std::string name() const override { return name_; }
  Tensor forward(const Tensor& input, const RunOptions& run) override;
  Tensor backward(const Tensor& grad_output, const RunOptions& run) override;
  std::vector<Parameter> parameters() override;
  std::vector<Buffer> buffers() override;
  void initialize(Random& rng) override;
  void clear_saved() override { saved_.clear(); }
  size_t saved_count() const override { return saved_.size(); }

  int32_t channels() const { return channels_; }
  Matrix& gamma() { return gamma_; }  // [1 x C]
  Matrix& beta() { return beta_; }
  Matrix& running_mean() { return running_mean_; }
  Matrix& running_var() { return running_var_; }

 private:
  struct Saved {
    Tensor output;                 // relu output (its sign is the ReLU mask)
    Matrix normalised;             // x_hat [rows x C]
    Eigen::RowVectorXf inv_std;    // 1 / sqrt(var + eps) used in the forward
    bool batch_statistics = false;
  };

  int32_t channels_;
  std::string name_;
  Matrix gamma_, gamma_grad_, beta_, beta_grad_;
  Matrix running_mean_, running_var_;
  std::vector<Saved> saved_;
};

}  // namespace evrace::nn
