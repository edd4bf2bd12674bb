#pragma once
// Naive dense references for the engine's layers, in double precision: loops over the full plane
// with the SparseConvNet semantics of SPEC.md section 2 (a mask marks the active sites). They
// share no code with the optimised kernels (no rulebooks, no hashing, no GEMM).

#include <cstdint>
#include <vector>

#include "evrace/nn/tensor.hpp"

namespace evrace::nn::reference {

// values [batch][channels][rows][cols], mask [batch][rows][cols].
struct Plane {
  int batch = 0, channels = 0, rows = 0, cols = 0;
  std::vector<double> values;
  std::vector<uint8_t> mask;

  Plane() = default;
  Plane(int batch_, int channels_, int rows_, int cols_);
  double& at(int b, int c, int r, int col) {
    return values[((static_cast<size_t>(b) * channels + c) * rows + r) * cols + col];
  }
  double at(int b, int c, int r, int col) const {
    return values[((static_cast<size_t>(b) * channels + c) * rows + r) * cols + col];
  }
  bool active(int b, int r, int col) const {
    return mask[(static_cast<size_t>(b) * rows + r) * cols + col] != 0;
  }
  void set_active(int b, int r, int col, bool on) {
    mask[(static_cast<size_t>(b) * rows + r) * cols + col] = on ? 1 : 0;
  }
};

// A conv weight [9][Cin][Cout] (offset-major, like the engine's storage) in double.
struct ConvWeight {
  int in_channels = 0, out_channels = 0;
  std::vector<double> w;     // index (k * Cin + i) * Cout + o
  std::vector<double> bias;  // empty: no bias
  double at(int k, int i, int o) const {
    return w[(static_cast<size_t>(k) * in_channels + i) * out_channels + o];
  }
};

Plane from_sparse(const Tensor& t);
ConvWeight conv_weight(const Matrix& weight, const Matrix* bias, int in_channels);

Plane submanifold_conv3x3(const Plane& in, const ConvWeight& w);
Plane strided_conv3x3(const Plane& in, const ConvWeight& w);
Plane max_pool3x3s2(const Plane& in);

// Batch norm + ReLU over the active sites; updates running_* in training mode.
Plane batch_norm_relu(const Plane& in, const std::vector<double>& gamma,
                      const std::vector<double>& beta, std::vector<double>& running_mean,
                      std::vector<double>& running_var, bool training);

// [batch][channels * rows * cols], zeros at inactive sites.
std::vector<std::vector<double>> sparse_to_dense(const Plane& in);

// x [batch][in], weight [in][out] row-major, bias [out] (may be empty).
std::vector<std::vector<double>> linear(const std::vector<std::vector<double>>& x,
                                        const std::vector<double>& weight,
                                        const std::vector<double>& bias, int out_features);

// Dense baseline layers: every position active. geometry: stride 1 + zero padding 1, or stride 2
// without padding; offset k = 3*kr + kc reads input (stride*r + kr - pad, stride*c + kc - pad).
Plane from_dense(const Tensor& t);  // all positions active
Plane dense_conv3x3(const Plane& in, const ConvWeight& w, int stride, int pad);
Plane dense_max_pool3x3s2(const Plane& in);  // max over all 9 inputs

// The ConvGRU of SPEC.md section 3 over the union of x's and h's masks (inactive = 0).
struct GruWeights {
  ConvWeight z, r, c;
};
Plane conv_gru(const Plane& x, const Plane& h, const GruWeights& w);

}  // namespace evrace::nn::reference
