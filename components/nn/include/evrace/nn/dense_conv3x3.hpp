#pragma once
// Dense 3x3 convolution for the dense baseline (SPEC.md section 3), on dense channel-major maps
// [batch x C*rows*cols]. Two geometries share one weight layout with the sparse convolutions
// ([9][Cin][Cout] stored [9*Cin x Cout], offset k = 3*kr + kc, input = stride*out + (kr, kc) - pad):
//  - kSame:    stride 1, zero padding 1, output plane = input plane;
//  - kStride2: stride 2, no padding, output plane (n-3)/2+1 (like StridedConv3x3).
// With kSame, k = 3*(dr+1)+(dc+1) for input = out + (dr, dc), the submanifold offset order, so the
// same weights give the same values as SubmanifoldConv3x3 on a fully active plane.
// Implementation: im2col per sample + one GEMM; one task per sample; the weight gradient sums the
// per-sample products in sample order (deterministic for any thread count).

#include <vector>

#include "evrace/nn/layer.hpp"

namespace evrace::nn {

enum class DenseConvGeometry { kSame, kStride2 };

class DenseConv3x3 : public Layer {
 public:
  DenseConv3x3(int32_t in_channels, int32_t out_channels, bool bias, DenseConvGeometry geometry,
               std::string name = "dense_conv3x3");

  std::string name() const override { return name_; }
  Tensor forward(const Tensor& input, const RunOptions& run) override;
  Tensor backward(const Tensor& grad_output, const RunOptions& run) override;
  std::vector<Parameter> parameters() override;
  // normal(0, sqrt(2 / (9 * Cin))), bias 0, like the sparse convolutions.
  void initialize(Random& rng) override;
  void clear_saved() override { saved_.clear(); }
  size_t saved_count() const override { return saved_.size(); }

  int32_t in_channels() const { return in_channels_; }
  int32_t out_channels() const { return out_channels_; }
  DenseConvGeometry geometry() const { return geometry_; }
  Matrix& weight() { return weight_; }
  Matrix& bias() { return bias_; }
  Matrix& weight_grad() { return weight_grad_; }
  Matrix& bias_grad() { return bias_grad_; }

  // Output plane size for an input of n rows (or columns); throws if n is too small.
  int32_t output_size(int32_t n) const;

 private:
  int32_t in_channels_;
  int32_t out_channels_;
  bool has_bias_;
  DenseConvGeometry geometry_;
  std::string name_;
  Matrix weight_, weight_grad_, bias_, bias_grad_;
  std::vector<Tensor> saved_;
};

}  // namespace evrace::nn
