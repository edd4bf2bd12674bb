#pragma once
// The event model's per-pixel pass at 4 (SSE2) or 8 (AVX2) lanes (simd.hpp): the scalar loop of
// EventModel::step, the same operations in the same order (bit-identical at every width).

#include <cstddef>
#include <cstdint>

namespace evrace::sim::kernels {

struct LogStep {
  const float* intensity;  // this sample's image
  const float* lp;         // filtered log intensity at the previous sample
  float* next;             // out: at this sample
  float* ref;              // per-pixel reference; quiet pixels get the leak drift
  const float* leak;       // leak drift rate per pixel
  const float* c_on;
  const float* c_off;
  float lin_log_dn, ln_lin_log_dn;     // linear-below level and its fast_ln
  float a_max, inv_bright, min_ratio;  // photoreceptor filter (used when `filter`)
  float dt;                            // [s]
  bool filter;
};

// Pixels 0.. in groups of `lanes`: writes next[] and the quiet pixels' ref[], raises max_change,
// appends the pixels that may cross a threshold to busy[] (increasing) and counts them in
// n_busy. Returns the first pixel left for the scalar tail (0 when lanes = 1).
size_t log_step(int lanes, const LogStep& s, size_t n, float& max_change, uint32_t* busy,
                size_t& n_busy);

}  // namespace evrace::sim::kernels
