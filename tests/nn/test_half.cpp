// fp16 conversion: round to nearest even, overflow, subnormals, NaN, exhaustive round trip.

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <limits>

#include "evrace/nn/half.hpp"

namespace evrace::nn {
namespace {

TEST(Half, GivenExactValues_WhenConverted_ThenKnownBitPatterns) {
  EXPECT_EQ(float_to_half(0.0F), 0x0000);
  EXPECT_EQ(float_to_half(-0.0F), 0x8000);
  EXPECT_EQ(float_to_half(1.0F), 0x3C00);
  EXPECT_EQ(float_to_half(-2.0F), 0xC000);
  EXPECT_EQ(float_to_half(65504.0F), 0x7BFF);
  EXPECT_EQ(float_to_half(std::ldexp(1.0F, -14)), 0x0400);  // smallest normal
  EXPECT_EQ(float_to_half(std::ldexp(1.0F, -24)), 0x0001);  // smallest subnormal
}

TEST(Half, GivenHalfwayValues_WhenConverted_ThenTiesGoToEven) {
  EXPECT_EQ(float_to_half(1.0F + std::ldexp(1.0F, -11)), 0x3C00);      // between 0x3C00 and 0x3C01
  EXPECT_EQ(float_to_half(1.0F + 3 * std::ldexp(1.0F, -11)), 0x3C02);  // between 0x3C01 and 0x3C02
  EXPECT_EQ(float_to_half(1.0F + std::ldexp(1.0F, -11) + std::ldexp(1.0F, -20)), 0x3C01);  // just above half
  EXPECT_EQ(float_to_half(65519.0F), 0x7BFF);
  EXPECT_EQ(float_to_half(65520.0F), 0x7C00);  // halfway to 65536: even is infinity
  EXPECT_EQ(float_to_half(std::ldexp(1.0F, -25)), 0x0000);        // half of the smallest subnormal
  EXPECT_EQ(float_to_half(3 * std::ldexp(1.0F, -25)), 0x0002);    // 1.5 units: to even 2
  EXPECT_EQ(float_to_half(std::ldexp(1023.5F, -24)), 0x0400);     // rounds up into the normals
}

TEST(Half, GivenSpecialValues_WhenConverted_ThenInfinityAndNaNKept) {
  EXPECT_EQ(float_to_half(std::numeric_limits<float>::infinity()), 0x7C00);
  EXPECT_EQ(float_to_half(-std::numeric_limits<float>::infinity()), 0xFC00);
  EXPECT_EQ(float_to_half(1e10F), 0x7C00);
  const uint16_t nan = float_to_half(std::numeric_limits<float>::quiet_NaN());
  EXPECT_EQ(nan & 0x7C00, 0x7C00);
  EXPECT_NE(nan & 0x03FF, 0);
  EXPECT_TRUE(std::isnan(half_to_float(0x7E00)));
}

TEST(Half, GivenEveryHalf_WhenRoundTripped_ThenSameBitsAndExactFloat) {
  for (uint32_t bits = 0; bits < 0x10000; ++bits) {
    const auto h = static_cast<uint16_t>(bits);
    const float f = half_to_float(h);
    if (std::isnan(f)) continue;
    ASSERT_EQ(float_to_half(f), h) << std::hex << bits;
  }
  EXPECT_EQ(half_to_float(0x3555), 0.333251953125F);
  EXPECT_EQ(half_to_float(0x0001), std::ldexp(1.0F, -24));
}

}  // namespace
}  // namespace evrace::nn
