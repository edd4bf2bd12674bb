#pragma once
// Elementwise tanh(x).

#include "evrace/nn/elementwise_activation.hpp"

namespace evrace::nn {

class Tanh : public ElementwiseActivation {
 public:
  explicit Tanh(std::string name = "tanh") : ElementwiseActivation(std::move(name)) {}

 protected:
  Matrix apply(const Matrix& x) const override;
  Matrix input_gradient(const Matrix& y, const Matrix& g) const override;
};

}  // namespace evrace::nn
