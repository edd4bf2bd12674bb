// binary16 <-> binary32 with explicit round-to-nearest-even on the dropped mantissa bits.

#include "evrace/nn/half.hpp"

#include <bit>
#include <cmath>

namespace evrace::nn {

namespace {

// q + 1 if the dropped part `rem` of `bits` bits is above half, or exactly half with q odd.
uint32_t round_even(uint32_t q, uint32_t rem, int bits) {
  const uint32_t half = 1U << (bits - 1);
  return (rem > half || (rem == half && (q & 1U) != 0)) ? q + 1 : q;
}

}  // namespace

uint16_t float_to_half(float value) {
  const auto x = std::bit_cast<uint32_t>(value);
  const auto sign = static_cast<uint16_t>((x >> 16) & 0x8000U);
  const uint32_t abs = x & 0x7fffffffU;
  if (abs >= 0x7f800000U) return static_cast<uint16_t>(sign | (abs > 0x7f800000U ? 0x7e00U : 0x7c00U));
  if (abs >= 0x477ff000U) return static_cast<uint16_t>(sign | 0x7c00U);  // >= 65520 rounds to infinity
  const uint32_t e = abs >> 23;
  if (abs < 0x38800000U) {  // below 2^-14: a subnormal half, in units of 2^-24
    if (abs <= 0x33000000U) return sign;  // <= 2^-25: ties to even give zero
    const uint32_t m = (abs & 0x7fffffU) | 0x800000U;
    const int shift = static_cast<int>(126 - e);
    return static_cast<uint16_t>(sign | round_even(m >> shift, m & ((1U << shift) - 1U), shift));
  }
  const uint32_t q = ((e - 112U) << 10) | ((abs & 0x7fffffU) >> 13);
  // A carry out of the mantissa correctly bumps the exponent.
  return static_cast<uint16_t>(sign | round_even(q, abs & 0x1fffU, 13));
}

float half_to_float(uint16_t bits) {
  const uint32_t sign = (uint32_t{bits} & 0x8000U) << 16;
  const uint32_t exp = (bits >> 10) & 0x1fU;
  const uint32_t mant = bits & 0x3ffU;
  if (exp == 0) {
    const float v = std::ldexp(static_cast<float>(mant), -24);
    return sign != 0 ? -v : v;
  }
  if (exp == 31) return std::bit_cast<float>(sign | 0x7f800000U | (mant << 13));
  return std::bit_cast<float>(sign | ((exp + 112U) << 23) | (mant << 13));
}

}  // namespace evrace::nn
