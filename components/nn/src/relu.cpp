#include "evrace/nn/relu.hpp"

namespace evrace::nn {

Matrix ReLU::apply(const Matrix& x) const {
  return x.array().max(0.0F).matrix();
}

Matrix ReLU::input_gradient(const Matrix& y, const Matrix& g) const {
  return (y.array() > 0.0F).select(g, 0.0F).matrix();
}

}  // namespace evrace::nn
