#include "evrace/nn/sigmoid.hpp"

namespace evrace::nn {

Matrix Sigmoid::apply(const Matrix& x) const {
  return (1.0F + (-x.array()).exp()).inverse().matrix();
}

Matrix Sigmoid::input_gradient(const Matrix& y, const Matrix& g) const {
  return (g.array() * y.array() * (1.0F - y.array())).matrix();
}

}  // namespace evrace::nn
