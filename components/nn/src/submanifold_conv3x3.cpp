// Submanifold 3x3: the active set's own (cached) rulebook; output sites = input sites.

#include "evrace/nn/submanifold_conv3x3.hpp"

namespace evrace::nn {

SubmanifoldConv3x3::SubmanifoldConv3x3(int32_t in_channels, int32_t out_channels, bool bias,
                                       std::string name)
    : Conv3x3(in_channels, out_channels, bias, std::move(name)) {}

const Rulebook& SubmanifoldConv3x3::rules_for(const ActiveSet& input, ActiveSetPtr& output) const {
  output = input.shared_from_this();
  return input.submanifold_rules();
}

}  // namespace evrace::nn
