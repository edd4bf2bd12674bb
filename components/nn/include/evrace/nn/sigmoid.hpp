#pragma once
// Elementwise 1 / (1 + exp(-x)).

#include "evrace/nn/elementwise_activation.hpp"

namespace evrace::nn {

class Sigmoid : public ElementwiseActivation {
 public:
  explicit Sigmoid(std::string name = "sigmoid") : ElementwiseActivation(std::move(name)) {}

 protected:
  Matrix apply(const Matrix& x) const override;
  Matrix input_gradient(const Matrix& y, const Matrix& g) const override;
};

}  // namespace evrace::nn
