#pragma once
// Shared part of the two rulebook convolutions (submanifold and strided): weight [9][Cin][Cout]
// stored as a [9*Cin x Cout] matrix (block k = W[k]), optional bias [1 x Cout], and the
// gather-GEMM-scatter forward/backward. Subclasses only say which rulebook and output set apply.

#include <string>
#include <vector>

#include "evrace/nn/layer.hpp"

namespace evrace::nn {

class Conv3x3 : public Layer {
 public:
  std::string name() const override { return name_; }
  Tensor forward(const Tensor& input, const RunOptions& run) override;
  Tensor backward(const Tensor& grad_output, const RunOptions& run) override;
  std::vector<Parameter> parameters() override;
  // normal(0, sqrt(2 / (9 * Cin))), bias 0 (SPEC.md section 2).
  void initialize(Random& rng) override;
  void clear_saved() override { saved_.clear(); }
  size_t saved_count() const override { return saved_.size(); }

  int32_t in_channels() const { return in_channels_; }
  int32_t out_channels() const { return out_channels_; }
  bool has_bias() const { return has_bias_; }
  Matrix& weight() { return weight_; }
  Matrix& bias() { return bias_; }  // [1 x Cout]; empty without bias
  Matrix& weight_grad() { return weight_grad_; }
  Matrix& bias_grad() { return bias_grad_; }

 protected:
  Conv3x3(int32_t in_channels, int32_t out_channels, bool bias, std::string name);
  // The rulebook that maps this input's sites to the output's, and the output active set.
  virtual const Rulebook& rules_for(const ActiveSet& input, ActiveSetPtr& output) const = 0;

 private:
  struct Saved {
    Tensor input;
    ActiveSetPtr output_sites;
  };

  int32_t in_channels_;
  int32_t out_channels_;
  bool has_bias_;
  std::string name_;
  Matrix weight_;
  Matrix weight_grad_;
  Matrix bias_;
  Matrix bias_grad_;
  std::vector<Saved> saved_;
};

}  // namespace evrace::nn
