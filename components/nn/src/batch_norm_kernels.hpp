#pragma once
// The loops of batch norm + ReLU (forward statistics, backward sums and input gradient) over a row-major [rows x C] block, vectorised over
// the channels (GCC vector extensions: 2 doubles per vector at the baseline ISA, 4 in an AVX2
// build of the same template). Each value takes the scalar loop's operations in the same order,
// and every sum still runs serially over the rows, so the results are bit for bit those of
// batch_norm_relu.cpp's scalar reference (no FMA: the AVX2 target does not include it).

#include <cstddef>

namespace evrace::nn::detail {

struct BatchNormBackward {
  const float* grad_output;  // [rows x C]
  const float* output;       // ReLU output: its sign is the mask
  const float* normalised;   // x_hat
  size_t rows = 0, channels = 0;
};

// Forward statistics of x [rows x C], rows > 0: mean[c] = (sum of x over the rows) / rows, then
// squares[c] = sum of (x - mean[c])^2 (both arrays zeroed by the caller).
void batch_norm_moments(const float* x, size_t rows, size_t channels, double* mean, double* squares);

// sum_g[c] += g, sum_g_xhat[c] += g * x_hat over the rows (g: the gradient after the ReLU).
void batch_norm_sums(const BatchNormBackward& b, double* sum_g, double* sum_g_xhat);

// grad_in = scale * (g - (sum_g + x_hat * sum_g_xhat) / rows) with batch statistics, else
// scale * g; scale per channel.
void batch_norm_grad_input(const BatchNormBackward& b, bool batch_statistics, const double* sum_g,
                           const double* sum_g_xhat, const double* scale, float* grad_in);

}  // namespace evrace::nn::detail
