#pragma once
// Submanifold convolution 3x3 (SPEC.md section 2): output sites = input sites;
// out(p) = sum over the 9 offsets d with p+d active of W[d]^T in(p+d) (+ bias),
// offset index 3*(dr+1)+(dc+1).

#include "evrace/nn/conv3x3.hpp"

namespace evrace::nn {

class SubmanifoldConv3x3 : public Conv3x3 {
 public:
  SubmanifoldConv3x3(int32_t in_channels, int32_t out_channels, bool bias,
                     std::string name = "submanifold_conv3x3");

 protected:
  const Rulebook& rules_for(const ActiveSet& input, ActiveSetPtr& output) const override;
};

}  // namespace evrace::nn
