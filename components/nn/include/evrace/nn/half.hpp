#pragma once
// IEEE 754 binary16 conversion for fp16 model storage: float -> half rounds to nearest, ties to
// even (overflow to infinity, gradual underflow to subnormals, NaN stays a quiet NaN with the
// sign kept); half -> float is exact.

#include <cstdint>

namespace evrace::nn {

uint16_t float_to_half(float value);
float half_to_float(uint16_t bits);

}  // namespace evrace::nn
