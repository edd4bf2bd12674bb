#pragma once
// A rulebook lists, for each of the 9 offsets of a 3x3 kernel, the (input site, output site)
// pairs that the kernel connects. Offset index k = 3*(dr+1)+(dc+1) for submanifold rules
// (input = output + (dr, dc)) and k = 3*dr+dc for stride-2 rules (input = 2*output + (dr, dc)).
// Within one offset the pairs are sorted by output index AND by input index (the map between
// them is a shift, so both orders agree); kernels rely on this to split work by ranges.

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace evrace::nn {

inline constexpr int kKernelOffsets = 9;

struct Rulebook {
  int32_t n_in = 0;
  int32_t n_out = 0;
  std::array<std::vector<int32_t>, kKernelOffsets> in_idx;
  std::array<std::vector<int32_t>, kKernelOffsets> out_idx;

  size_t pair_count() const;
};

}  // namespace evrace::nn
