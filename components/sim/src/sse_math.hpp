#pragma once
// Four-lane SSE2 versions of the simulator's per-pixel float helpers (SSE2 is the x86-64 baseline,
// so no run-time dispatch is needed). Each one performs exactly the scalar code's operations in
// the same order (no FMA), so results are bit-identical to the scalar paths kept for the tails
// and for non-x86 builds; the tests compare both.
#if defined(__SSE2__)
#define EVRACE_SIM_SSE2 1
#include <emmintrin.h>

namespace evrace::sim::sse {

// Bitwise select: mask ? a : b (mask lanes all ones or all zeros).
inline __m128 select(__m128 mask, __m128 a, __m128 b) {
  return _mm_or_ps(_mm_and_ps(mask, a), _mm_andnot_ps(mask, b));
}

// floor(a) as the scalar "truncate, then subtract (t > a)" (exact for |a| < 2^31).
inline __m128 floor_ps(__m128 a) {
  const __m128 t = _mm_cvtepi32_ps(_mm_cvttps_epi32(a));
  return _mm_sub_ps(t, _mm_and_ps(_mm_cmpgt_ps(t, a), _mm_set1_ps(1.0f)));
}

// std::max(a, b) and std::min(a, b) with std's operand order (return a unless b is larger/smaller):
// _mm_max_ps(x, y) returns y unless x > y.
inline __m128 std_max(__m128 a, __m128 b) { return _mm_max_ps(b, a); }
inline __m128 std_min(__m128 a, __m128 b) { return _mm_min_ps(b, a); }

inline __m128 abs_ps(__m128 a) { return _mm_andnot_ps(_mm_set1_ps(-0.0f), a); }

// ln(x), the scalar fast_ln of event_model.cpp lane by lane (x > 0).
inline __m128 fast_ln(__m128 x) {
  const __m128i bits = _mm_castps_si128(x);
  __m128i e = _mm_sub_epi32(_mm_and_si128(_mm_srli_epi32(bits, 23), _mm_set1_epi32(0xff)),
                            _mm_set1_epi32(127));
  __m128 m = _mm_castsi128_ps(_mm_or_si128(_mm_and_si128(bits, _mm_set1_epi32(0x007fffff)),
                                           _mm_set1_epi32(0x3f800000)));
  const __m128 big = _mm_cmpgt_ps(m, _mm_set1_ps(1.41421356f));
  m = select(big, _mm_mul_ps(m, _mm_set1_ps(0.5f)), m);
  e = _mm_sub_epi32(e, _mm_castps_si128(big));  // all-ones lane = -1: ++e
  const __m128 one = _mm_set1_ps(1.0f);
  const __m128 s = _mm_div_ps(_mm_sub_ps(m, one), _mm_add_ps(m, one));
  const __m128 s2 = _mm_mul_ps(s, s);
  __m128 series = _mm_add_ps(_mm_set1_ps(0.4f), _mm_mul_ps(s2, _mm_set1_ps(2.0f / 7.0f)));
  series = _mm_add_ps(_mm_set1_ps(2.0f / 3.0f), _mm_mul_ps(s2, series));
  series = _mm_add_ps(_mm_set1_ps(2.0f), _mm_mul_ps(s2, series));
  series = _mm_mul_ps(s, series);
  return _mm_add_ps(_mm_mul_ps(_mm_cvtepi32_ps(e), _mm_set1_ps(0.693147181f)), series);
}

}  // namespace evrace::sim::sse
#endif
