#pragma once
// Sparse max pooling 3x3, stride 2 (SPEC.md section 2): the stride-2 active-set rule; each output
// is the max over its ACTIVE inputs, per channel. Ties go to the first input in offset order
// (3*dr+dc), and backward routes the gradient to that input only.

#include <vector>

#include "evrace/nn/layer.hpp"

namespace evrace::nn {

class SparseMaxPool3x3s2 : public Layer {
 public:
  explicit SparseMaxPool3x3s2(std::string name = "sparse_max_pool3x3s2")
      : name_(std::move(name)) {}

  std::string name() const override { return name_; }
  Tensor forward(const Tensor& input, const RunOptions& run) override;
  Tensor backward(const Tensor& grad_output, const RunOptions& run) override;
  void clear_saved() override { saved_.clear(); }
  size_t saved_count() const override { return saved_.size(); }

 private:
  using IndexMatrix = Eigen::Matrix<int32_t, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  struct Saved {
    ActiveSetPtr input_sites;
    ActiveSetPtr output_sites;
    IndexMatrix argmax;  // [n_out x C]: input site index of each output's max
  };

  std::string name_;
  std::vector<Saved> saved_;
};

}  // namespace evrace::nn
