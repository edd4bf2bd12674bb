// Shared Layer helpers.

#include "evrace/nn/layer.hpp"

namespace evrace::nn {

void Layer::zero_grad() {
  for (Parameter& p : parameters()) {
    p.grad->setZero();
  }
}

}  // namespace evrace::nn
