#pragma once
// Elementwise 1 / (1 + exp(-x)) on a sparse or dense tensor (layout and active set kept).

#include <vector>

#include "evrace/nn/layer.hpp"

namespace evrace::nn {

class Sigmoid : public Layer {
 public:
  explicit Sigmoid(std::string name = "sigmoid") : name_(std::move(name)) {}

  std::string name() const override { return name_; }
  Tensor forward(const Tensor& input, const RunOptions& run) override;
  Tensor backward(const Tensor& grad_output, const RunOptions& run) override;
  void clear_saved() override { saved_.clear(); }
  size_t saved_count() const override { return saved_.size(); }

 private:
  std::string name_;
  std::vector<Tensor> saved_;  // the output: the derivative is a function of it
};

}  // namespace evrace::nn
