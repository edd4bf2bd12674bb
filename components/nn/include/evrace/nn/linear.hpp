#pragma once
// Fully connected layer on a dense tensor: y = x W + b, W [in x out], b [1 x out]. Any dense
// input with `in` features per sample is accepted (e.g. a flattened 256 x 5 x 7 map); the output
// is a dense [batch x out] vector tensor. Initialisation: normal(0, sqrt(2 / in)), bias 0 (SPEC.md
// fixes only the convolutions; this is the same He rule for a 1x1 "kernel").

#include <optional>
#include <vector>

#include "evrace/nn/half_weights.hpp"

#include "evrace/nn/layer.hpp"

namespace evrace::nn {

class Linear : public Layer {
 public:
  Linear(int32_t in_features, int32_t out_features, bool bias = true,
         std::string name = "linear");

  std::string name() const override { return name_; }
  Tensor forward(const Tensor& input, const RunOptions& run) override;
  Tensor backward(const Tensor& grad_output, const RunOptions& run) override;
  std::vector<Parameter> parameters() override;
  void initialize(Random& rng) override;
  void clear_saved() override { saved_.clear(); }
  size_t saved_count() const override { return saved_.size(); }

  // Inference from an exact half copy of the weight (HalfWeights): returns true when the copy is
  // made (every weight is a half, the CPU has AVX2 + FMA + F16C). Forwards that do not record, of
  // at most kHalfBatch samples, then use it. parameters() and weight() drop it: they are how
  // weights change.
  static constexpr Eigen::Index kHalfBatch = 2;
  bool use_half_weights();
  bool half_weights_active() const { return half_.has_value(); }

  Matrix& weight() {
    half_.reset();
    return weight_;
  }
  Matrix& bias() { return bias_; }
  Matrix& weight_grad() { return weight_grad_; }
  Matrix& bias_grad() { return bias_grad_; }

 private:
  int32_t in_features_;
  int32_t out_features_;
  bool has_bias_;
  std::string name_;
  Matrix weight_, weight_grad_, bias_, bias_grad_;
  std::vector<Tensor> saved_;
  std::optional<HalfWeights> half_;
};

}  // namespace evrace::nn
