#pragma once
// Procedural surface textures, evaluated with a box filter over the pixel footprint so that
// pattern edges move smoothly (events come from small intensity changes; aliasing would flicker).

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

namespace evrace::sim {

// Albedo in [0, 1] at surface coordinates (u, v) in metres:
//   checker of square cells `cell_m` alternating albedo_a / albedo_b, times a smooth variation
//   1 + variation * sin(2 pi u / variation_period_m) * sin(2 pi v / variation_period_m).
struct Texture {
  double cell_m = 0.5;
  double albedo_a = 0.3;
  double albedo_b = 0.6;
  double variation = 0.0;          // 0..0.5
  double variation_period_m = 3.0;

  // footprint_u / footprint_v: width of the pixel's footprint along u and v [m].
  float sample(double u, double v, double footprint_u, double footprint_v) const;
};

// Inline: called once per pixel by the renderer.
namespace texture_detail {

// floor() for |x| < 2^31 without a library call (baseline x86-64 has no SSE4.1 round).
inline float fast_floor(float x) {
  const auto f = static_cast<float>(static_cast<int32_t>(x));
  return f > x ? f - 1.0f : f;
}

// Integral from 0 to x of the square wave that is 0 on [0, 1) and 1 on [1, 2), period 2.
inline float square_integral(float x) {
  const float half = fast_floor(0.5f * x);
  const float r = x - 2.0f * half;
  return half + std::max(r - 1.0f, 0.0f);
}

// Fraction of [x - w/2, x + w/2] that lies in odd cells (x, w in cell units).
inline float odd_fraction(float x, float w) {
  if (w < 1e-4f) {
    const float r = x - 2.0f * fast_floor(0.5f * x);
    return r >= 1.0f ? 1.0f : 0.0f;
  }
  if (w > 4.0f) return 0.5f;  // far away: the average
  return (square_integral(x + 0.5f * w) - square_integral(x - 0.5f * w)) / w;
}

}  // namespace texture_detail

inline float Texture::sample(double u, double v, double footprint_u, double footprint_v) const {
  using texture_detail::odd_fraction;
  const auto inv = static_cast<float>(1.0 / cell_m);
  const float fu =
      odd_fraction(static_cast<float>(u) * inv, static_cast<float>(footprint_u) * inv);
  const float fv =
      odd_fraction(static_cast<float>(v) * inv, static_cast<float>(footprint_v) * inv);
  // Box-filtered XOR of the two square waves (they are independent along u and v).
  const float b_share = fu * (1.0f - fv) + fv * (1.0f - fu);
  double albedo = albedo_a + (albedo_b - albedo_a) * b_share;
  if (variation != 0.0) {
    const double k = 2.0 * std::numbers::pi / variation_period_m;
    albedo *= 1.0 + variation * std::sin(k * u) * std::sin(k * v);
  }
  return static_cast<float>(albedo);
}

}  // namespace evrace::sim
