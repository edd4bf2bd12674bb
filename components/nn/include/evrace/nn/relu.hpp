#pragma once
// Elementwise max(x, 0).

#include "evrace/nn/elementwise_activation.hpp"

namespace evrace::nn {

class ReLU : public ElementwiseActivation {
 public:
  explicit ReLU(std::string name = "relu") : ElementwiseActivation(std::move(name)) {}

 protected:
  Matrix apply(const Matrix& x) const override;
  Matrix input_gradient(const Matrix& y, const Matrix& g) const override;
};

}  // namespace evrace::nn
