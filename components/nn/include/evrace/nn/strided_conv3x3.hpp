#pragma once
// Convolution 3x3, stride 2, no padding (SPEC.md section 2): output plane (n-3)/2+1; an output
// site is active iff any input in rows/cols [2o, 2o+2] is active; it sums over the active inputs
// only, offset index 3*dr+dc for input (2*row+dr, 2*col+dc).

#include "evrace/nn/conv3x3.hpp"

namespace evrace::nn {

class StridedConv3x3 : public Conv3x3 {
 public:
  StridedConv3x3(int32_t in_channels, int32_t out_channels, bool bias,
                 std::string name = "strided_conv3x3");

 protected:
  const Rulebook& rules_for(const ActiveSet& input, ActiveSetPtr& output) const override;
};

}  // namespace evrace::nn
