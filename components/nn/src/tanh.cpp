#include "evrace/nn/tanh.hpp"

namespace evrace::nn {

Matrix Tanh::apply(const Matrix& x) const {
  return x.array().tanh().matrix();
}

Matrix Tanh::input_gradient(const Matrix& y, const Matrix& g) const {
  return (g.array() * (1.0F - y.array().square())).matrix();
}

}  // namespace evrace::nn
