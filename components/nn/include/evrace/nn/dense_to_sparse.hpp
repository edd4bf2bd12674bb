#pragma once
// Dense to sparse (SPEC.md section 2): a site is active iff any of its channels is non-zero;
// the output keeps the input's plane and batch, sites in (batch, row, col) order. Backward
// scatters the sparse gradient into a zero-filled dense map (inactive positions get zero: the
// activity test is a step function with no gradient).

#include <vector>

#include "evrace/nn/layer.hpp"

namespace evrace::nn {

class DenseToSparse : public Layer {
 public:
  explicit DenseToSparse(std::string name = "dense_to_sparse") : name_(std::move(name)) {}

  std::string name() const override { return name_; }
  Tensor forward(const Tensor& input, const RunOptions& run) override;
  Tensor backward(const Tensor& grad_output, const RunOptions& run) override;
  void clear_saved() override { saved_.clear(); }
  size_t saved_count() const override { return saved_.size(); }

 private:
  std::string name_;
  std::vector<ActiveSetPtr> saved_;  // the output's active set (plane and batch included)
};

}  // namespace evrace::nn
