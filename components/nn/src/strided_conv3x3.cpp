// Strided 3x3/2: the active set's (cached) stride-2 rule, shared with max pooling.

#include "evrace/nn/strided_conv3x3.hpp"

namespace evrace::nn {

StridedConv3x3::StridedConv3x3(int32_t in_channels, int32_t out_channels, bool bias,
                               std::string name)
    : Conv3x3(in_channels, out_channels, bias, std::move(name)) {}

const Rulebook& StridedConv3x3::rules_for(const ActiveSet& input, ActiveSetPtr& output) const {
  const Downsample& down = input.downsample();
  output = down.output;
  return down.rules;
}

}  // namespace evrace::nn
