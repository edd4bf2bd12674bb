#pragma once
// Sparse to dense (SPEC.md section 2): [batch x C*rows*cols], channel-major per sample
// (index c*rows*cols + row*cols + col, the flatten order of SPEC.md section 3), zeros at
// inactive sites.

#include <vector>

#include "evrace/nn/layer.hpp"

namespace evrace::nn {

class SparseToDense : public Layer {
 public:
  explicit SparseToDense(std::string name = "sparse_to_dense") : name_(std::move(name)) {}

  std::string name() const override { return name_; }
  Tensor forward(const Tensor& input, const RunOptions& run) override;
  Tensor backward(const Tensor& grad_output, const RunOptions& run) override;
  void clear_saved() override { saved_.clear(); }
  size_t saved_count() const override { return saved_.size(); }

 private:
  std::string name_;
  std::vector<Tensor> saved_;  // the input's layout (values left empty)
};

}  // namespace evrace::nn
