#pragma once
// Dense max pooling 3x3, stride 2, no padding, on channel-major maps: output plane (n-3)/2+1, the
// max over all 9 inputs per channel. Ties go to the first input in offset order (3*kr+kc), which
// alone receives the gradient (the sparse pool's rule).

#include <vector>

#include "evrace/nn/layer.hpp"

namespace evrace::nn {

class DenseMaxPool3x3s2 : public Layer {
 public:
  explicit DenseMaxPool3x3s2(std::string name = "dense_max_pool3x3s2") : name_(std::move(name)) {}

  std::string name() const override { return name_; }
  Tensor forward(const Tensor& input, const RunOptions& run) override;
  Tensor backward(const Tensor& grad_output, const RunOptions& run) override;
  void clear_saved() override { saved_.clear(); }
  size_t saved_count() const override { return saved_.size(); }

 private:
  using IndexMatrix = Eigen::Matrix<int32_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  struct Saved {
    int32_t channels = 0, rows = 0, cols = 0;  // the input's shape
    IndexMatrix argmax;  // [batch x C*out_rows*out_cols]: input pixel (row*cols+col) of the max
  };

  std::string name_;
  std::vector<Saved> saved_;
};

}  // namespace evrace::nn
