#include "evrace/sim/simd.hpp"

#include <fmt/core.h>

#include <stdexcept>

#include "lanes.hpp"

namespace evrace::sim {

int widest_simd_lanes() {
#if defined(EVRACE_SIM_LANES) && defined(__x86_64__)
  // libgcc's check includes the OS's support for the AVX register state (XGETBV).
  static const int lanes =
      __builtin_cpu_supports("avx2") && __builtin_cpu_supports("popcnt") ? 8 : 4;
  return lanes;
#elif defined(EVRACE_SIM_LANES)
  return 4;
#else
  return 1;
#endif
}

int resolve_simd_lanes(int requested, const char* what) {
  if (requested == 0) return widest_simd_lanes();
  if (requested != 1 && requested != 4 && requested != 8) {
    throw std::invalid_argument(
        fmt::format("{} simd_lanes = {} is not 0 (widest), 1, 4 or 8", what, requested));
  }
  if (requested > widest_simd_lanes()) {
    throw std::invalid_argument(fmt::format(
        "{} simd_lanes = {}: this CPU or build runs at most {} lanes", what, requested,
        widest_simd_lanes()));
  }
  return requested;
}

}  // namespace evrace::sim
