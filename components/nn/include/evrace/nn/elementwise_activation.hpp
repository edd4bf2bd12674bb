#pragma once
// Base of the elementwise activations (ReLU, Sigmoid, Tanh) on a sparse or dense tensor (layout
// and active set kept). Each derivative is a function of the output, so the output is what a
// recorded forward saves; subclasses give only the function and that derivative.

#include <string>
#include <vector>

#include "evrace/nn/layer.hpp"

namespace evrace::nn {

class ElementwiseActivation : public Layer {
 public:
  std::string name() const override { return name_; }
  Tensor forward(const Tensor& input, const RunOptions& run) override;
  Tensor backward(const Tensor& grad_output, const RunOptions& run) override;
  void clear_saved() override { saved_.clear(); }
  size_t saved_count() const override { return saved_.size(); }
  // The output of the latest recorded forward (nullptr if none is saved): what a unit did on it.
  const Tensor* last_saved() const { return saved_.empty() ? nullptr : &saved_.back(); }

 protected:
  explicit ElementwiseActivation(std::string name) : name_(std::move(name)) {}
  virtual Matrix apply(const Matrix& x) const = 0;
  // Gradient with respect to the input, from the saved output y and the output gradient g.
  virtual Matrix input_gradient(const Matrix& y, const Matrix& g) const = 0;

 private:
  std::string name_;
  std::vector<Tensor> saved_;  // outputs of recorded forwards (LIFO)
};

}  // namespace evrace::nn
