#pragma once
// Batch norm + ReLU on a dense channel-major map [batch x C*rows*cols]: per channel, statistics
// over all batch*rows*cols positions (what torch.nn.BatchNorm2d does), the same eps, momentum,
// running-statistics rule and parameters as BatchNormReLU, which it reuses on the map reshaped to
// [batch*rows*cols x C] (position-major, so the statistics are summed in a fixed order).

#include <vector>

#include "evrace/nn/batch_norm_relu.hpp"

namespace evrace::nn {

class DenseBatchNormReLU : public Layer {
 public:
  explicit DenseBatchNormReLU(int32_t channels, std::string name = "dense_batch_norm_relu");

  std::string name() const override { return inner_.name(); }
  Tensor forward(const Tensor& input, const RunOptions& run) override;
  Tensor backward(const Tensor& grad_output, const RunOptions& run) override;
  std::vector<Parameter> parameters() override { return inner_.parameters(); }
  std::vector<Buffer> buffers() override { return inner_.buffers(); }
  void initialize(Random& rng) override { inner_.initialize(rng); }
  void clear_saved() override {
    inner_.clear_saved();
    shapes_.clear();
  }
  size_t saved_count() const override { return shapes_.size(); }

  BatchNormReLU& inner() { return inner_; }

 private:
  struct Shape {
    int32_t batch = 0, rows = 0, cols = 0;
  };
  BatchNormReLU inner_;
  std::vector<Shape> shapes_;
};

// [batch x C*H*W] channel-major <-> [batch*H*W x C] position-major (row = (b*H + r)*W + c).
Matrix channel_major_to_rows(const Matrix& values, int32_t channels, int32_t plane);
Matrix rows_to_channel_major(const Matrix& rows, int32_t batch, int32_t channels, int32_t plane);

}  // namespace evrace::nn
