#pragma once
// N-lane float helpers for the simulator's per-pixel loops, written once with GCC/Clang vector
// extensions. A kernel is a template over the lane count N, always inlined into its caller, so the
// same source becomes SSE2 code (N = 4) in a plain function and AVX2 code (N = 8) inside a
// function marked target("avx2") (run-time dispatch, simd.hpp). Each helper performs exactly the
// scalar code's operations in the same order, and -ffp-contract=off keeps FMA out, so every width
// gives results bit-identical to the scalar loops (tests/sim/test_simd_paths.cpp).
#if defined(__GNUC__) && (defined(__x86_64__) || defined(__aarch64__))
#define EVRACE_SIM_LANES 1

#include <bit>
#include <cstdint>
#include <cstring>

// Passing 32-byte vectors between functions compiled for different ISAs would change the ABI;
// these helpers and the kernels built on them are always inlined, so no such call exists (the
// kernel files include this header and so inherit the pragma).
#pragma GCC diagnostic ignored "-Wpsabi"
// Not 16 lanes: GCC 12 lowers these generic compares and selects at 512 bits (AVX-512 mask
// registers) lane by lane; measured 2x slower than 8 lanes on this project's Zen 5 machine.

#define EVRACE_LANES_INLINE [[gnu::always_inline]] inline

namespace evrace::sim::lanes {

template <int N>
struct V {
  typedef float F __attribute__((vector_size(4 * N)));    // floats
  typedef int32_t I __attribute__((vector_size(4 * N)));  // lane masks (all ones / zeros), ints
  typedef int16_t S __attribute__((vector_size(2 * N)));  // int16 per lane (quad ids)
  typedef int16_t S2 __attribute__((vector_size(4 * N)));  // 2N int16 (a full register)
  typedef uint8_t B2 __attribute__((vector_size(2 * N)));  // 2N bytes
  typedef int8_t B __attribute__((vector_size(N)));       // one byte per lane
};

template <class T, class E>
EVRACE_LANES_INLINE T splat(E value) {
  T r;
  for (int k = 0; k < static_cast<int>(sizeof(T) / sizeof(E)); ++k) r[k] = value;
  return r;
}

template <class T, class E>
EVRACE_LANES_INLINE T load(const E* p) {
  T r;
  std::memcpy(&r, p, sizeof r);
  return r;
}

template <class T, class E>
EVRACE_LANES_INLINE void store(E* p, const T& v) {
  std::memcpy(p, &v, sizeof v);
}

// base + 0.5, base + 1.5, ... (pixel centres of lanes; exact for base < 2^22).
template <class F>
EVRACE_LANES_INLINE F centres(float base) {
  F r;
  for (int k = 0; k < static_cast<int>(sizeof(F) / 4); ++k) r[k] = base + (static_cast<float>(k) + 0.5f);
  return r;
}

// floor(a) as the scalar "truncate, then subtract 1 where the truncation is above" (|a| < 2^31).
template <class F>
EVRACE_LANES_INLINE F floor(F a) {
  using I = decltype(a < a);
  const F t = __builtin_convertvector(__builtin_convertvector(a, I), F);
  return t > a ? t - 1.0f : t;
}

#if defined(__x86_64__)
// 8 lanes exist only inside the kernels marked target("avx2"), so there floor can be AVX's one
// rounding instruction (mode 9: toward -inf, no precision exception) instead of two conversions,
// a compare and a select. It is written as asm because GCC lets a helper built for the baseline
// ISA call no AVX intrinsic, even one always inlined into an AVX2 function. The same values as
// the generic floor for |a| < 2^31 (only the sign of a zero result may differ, which no caller
// can see: each adds the floor to or subtracts it from a value before any compare).
EVRACE_LANES_INLINE V<8>::F floor(V<8>::F a) {
  V<8>::F r;
  asm("vroundps $9, %1, %0" : "=x"(r) : "x"(a));
  return r;
}
#endif

// 1.0f where the mask is set, else 0.0f (the scalar static_cast<float>(bool)).
template <class F, class I>
EVRACE_LANES_INLINE F ones(I mask) {
  return mask ? splat<F>(1.0f) : splat<F>(0.0f);
}

// std::max / std::min with std's operand order.
template <class F>
EVRACE_LANES_INLINE F std_max(F a, F b) {
  return a < b ? b : a;
}
template <class F>
EVRACE_LANES_INLINE F std_min(F a, F b) {
  return b < a ? b : a;
}

template <class F>
EVRACE_LANES_INLINE F abs(F a) {
  using I = decltype(a < a);
  return std::bit_cast<F>(std::bit_cast<I>(a) & 0x7fffffff);
}

// Whether any lane is set. Folded in halves (the plain lane loop became 8 extracts and 7 ORs).
template <class I>
EVRACE_LANES_INLINE bool any(I mask) {
  constexpr int n = static_cast<int>(sizeof(I) / 4);
  if constexpr (n == 8) {
    typedef int32_t I4 __attribute__((vector_size(16)));
    const I4 lo = __builtin_shufflevector(mask, mask, 0, 1, 2, 3);
    const I4 hi = __builtin_shufflevector(mask, mask, 4, 5, 6, 7);
    return any(lo | hi);
  } else if constexpr (n == 4) {
    typedef int64_t Q __attribute__((vector_size(16)));
    const Q q = std::bit_cast<Q>(mask);
    return (q[0] | q[1]) != 0;
  } else {
    int32_t acc = 0;
    for (int k = 0; k < n; ++k) acc |= mask[k];
    return acc != 0;
  }
}

template <class F>
EVRACE_LANES_INLINE float max_lane(F a) {
  float m = a[0];
  for (int k = 1; k < static_cast<int>(sizeof(F) / 4); ++k) m = m < a[k] ? a[k] : m;
  return m;
}

// ln(x), the scalar fast_ln of event_model.cpp lane by lane (x > 0).
template <class F>
EVRACE_LANES_INLINE F fast_ln(F x) {
  using I = decltype(x < x);
  const I bits = std::bit_cast<I>(x);
  I e = ((bits >> 23) & 0xff) - 127;
  F m = std::bit_cast<F>((bits & 0x007fffff) | 0x3f800000);
  const I big = m > 1.41421356f;
  m = big ? m * 0.5f : m;
  e = e - big;  // all-ones lane = -1: ++e
  const F s = (m - 1.0f) / (m + 1.0f);
  const F s2 = s * s;
  const F series = s * (2.0f + s2 * (2.0f / 3.0f + s2 * (0.4f + s2 * (2.0f / 7.0f))));
  return __builtin_convertvector(e, F) * 0.693147181f + series;
}

}  // namespace evrace::sim::lanes

#endif
