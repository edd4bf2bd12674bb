// Dense 3x3 convolution: im2col per sample, one GEMM, col2im for the input gradient.

#include "evrace/nn/dense_conv3x3.hpp"

#include <cmath>
#include <stdexcept>

namespace evrace::nn {

namespace {

struct Geometry {
  int32_t stride, pad, in_rows, in_cols, out_rows, out_cols;
};

// cols [out_rows*out_cols x 9*Cin]: column k*Cin + i holds input channel i at offset k.
void im2col(const float* x, int32_t cin, const Geometry& g, Matrix& cols) {
  cols.setZero(int64_t{g.out_rows} * g.out_cols, int64_t{9} * cin);
  const int64_t plane = int64_t{g.in_rows} * g.in_cols;
  for (int32_t orow = 0; orow < g.out_rows; ++orow) {
    for (int32_t ocol = 0; ocol < g.out_cols; ++ocol) {
      const int64_t o = int64_t{orow} * g.out_cols + ocol;
      for (int k = 0; k < 9; ++k) {
        const int32_t r = g.stride * orow + k / 3 - g.pad;
        const int32_t c = g.stride * ocol + k % 3 - g.pad;
        if (r < 0 || r >= g.in_rows || c < 0 || c >= g.in_cols) continue;
        const int64_t pixel = int64_t{r} * g.in_cols + c;
        for (int32_t i = 0; i < cin; ++i) cols(o, int64_t{k} * cin + i) = x[i * plane + pixel];
      }
    }
  }
}

void col2im_add(const Matrix& cols, int32_t cin, const Geometry& g, float* x) {
  const int64_t plane = int64_t{g.in_rows} * g.in_cols;
  for (int32_t orow = 0; orow < g.out_rows; ++orow) {
    for (int32_t ocol = 0; ocol < g.out_cols; ++ocol) {
      const int64_t o = int64_t{orow} * g.out_cols + ocol;
      for (int k = 0; k < 9; ++k) {
        const int32_t r = g.stride * orow + k / 3 - g.pad;
        const int32_t c = g.stride * ocol + k % 3 - g.pad;
        if (r < 0 || r >= g.in_rows || c < 0 || c >= g.in_cols) continue;
        const int64_t pixel = int64_t{r} * g.in_cols + c;
        for (int32_t i = 0; i < cin; ++i) x[i * plane + pixel] += cols(o, int64_t{k} * cin + i);
      }
    }
  }
}

using MapConst = Eigen::Map<const Matrix>;
using MapMut = Eigen::Map<Matrix>;

}  // namespace

DenseConv3x3::DenseConv3x3(int32_t in_channels, int32_t out_channels, bool bias,
                           DenseConvGeometry geometry, std::string name)
    : in_channels_(in_channels), out_channels_(out_channels), has_bias_(bias),
      geometry_(geometry), name_(std::move(name)) {
  if (in_channels <= 0 || out_channels <= 0) {
    throw std::invalid_argument(name_ + ": channel counts must be positive, got " +
                                std::to_string(in_channels) + " -> " + std::to_string(out_channels));
  }
  weight_ = Matrix::Zero(int64_t{9} * in_channels, out_channels);
  weight_grad_ = Matrix::Zero(weight_.rows(), weight_.cols());
  if (has_bias_) {
    bias_ = Matrix::Zero(1, out_channels);
    bias_grad_ = Matrix::Zero(1, out_channels);
  }
}

std::vector<Parameter> DenseConv3x3::parameters() {
  std::vector<Parameter> p{{name_ + ".weight", &weight_, &weight_grad_}};
  if (has_bias_) p.push_back({name_ + ".bias", &bias_, &bias_grad_});
  return p;
}

void DenseConv3x3::initialize(Random& rng) {
  fill_normal(weight_, rng, std::sqrt(2.0 / (9.0 * in_channels_)));
  if (has_bias_) bias_.setZero();
}

int32_t DenseConv3x3::output_size(int32_t n) const {
  if (geometry_ == DenseConvGeometry::kSame) {
    if (n < 1) throw std::invalid_argument(name_ + ": empty plane");
    return n;
  }
  if (n < 3) {
    throw std::invalid_argument(name_ + ": stride-2 convolution needs a plane of at least 3, got " +
                                std::to_string(n));
  }
  return (n - 3) / 2 + 1;
}

Tensor DenseConv3x3::forward(const Tensor& input, const RunOptions& run) {
  if (input.is_sparse()) throw std::invalid_argument(name_ + ": expects a dense map, got a sparse tensor");
  require_dense(input, int64_t{in_channels_} * input.rows * input.cols, name_);
  if (input.channels != in_channels_) {
    throw std::invalid_argument(name_ + ": expects " + std::to_string(in_channels_) +
                                " channels, got " + std::to_string(input.channels));
  }
  const bool same = geometry_ == DenseConvGeometry::kSame;
  const Geometry g{same ? 1 : 2, same ? 1 : 0, input.rows, input.cols, output_size(input.rows),
                   output_size(input.cols)};
  const int64_t in_plane = int64_t{g.in_rows} * g.in_cols;
  const int64_t out_plane = int64_t{g.out_rows} * g.out_cols;
  const auto batch = static_cast<int32_t>(input.values.rows());
  Matrix out(batch, out_channels_ * out_plane);
  parallel_for(run.pool, batch, [&](int b) {
    Matrix cols;
    im2col(input.values.data() + b * in_channels_ * in_plane, in_channels_, g, cols);
    Matrix y = cols * weight_;  // [out_plane x Cout]
    if (has_bias_) y.rowwise() += bias_.row(0);
    MapMut(out.data() + b * out_channels_ * out_plane, out_channels_, out_plane) = y.transpose();
  });
  if (run.record) saved_.push_back(input);
  if (batch == 0) {
    Tensor t;
    t.values = std::move(out);
    t.channels = out_channels_;
    t.rows = g.out_rows;
    t.cols = g.out_cols;
    return t;
  }
  return make_dense(std::move(out), out_channels_, g.out_rows, g.out_cols);
}

Tensor DenseConv3x3::backward(const Tensor& grad_output, const RunOptions& run) {
  if (saved_.empty()) throw std::logic_error(name_ + ": backward without a recorded forward");
  Tensor input = std::move(saved_.back());
  saved_.pop_back();
  const bool same = geometry_ == DenseConvGeometry::kSame;
  const Geometry g{same ? 1 : 2, same ? 1 : 0, input.rows, input.cols, output_size(input.rows),
                   output_size(input.cols)};
  const int64_t in_plane = int64_t{g.in_rows} * g.in_cols;
  const int64_t out_plane = int64_t{g.out_rows} * g.out_cols;
  if (grad_output.is_sparse() || grad_output.channels != out_channels_ || grad_output.rows != g.out_rows ||
      grad_output.cols != g.out_cols || grad_output.values.rows() != input.values.rows()) {
    throw std::invalid_argument(name_ + ": gradient shape differs from the forward output");
  }
  const auto batch = static_cast<int32_t>(input.values.rows());
  Tensor grad_in = zeros_like(input);
  std::vector<Matrix> weight_parts(static_cast<size_t>(batch));
  parallel_for(run.pool, batch, [&](int b) {
    Matrix cols;
    im2col(input.values.data() + b * in_channels_ * in_plane, in_channels_, g, cols);
    const Matrix gy =
        MapConst(grad_output.values.data() + b * out_channels_ * out_plane, out_channels_, out_plane)
            .transpose();  // [out_plane x Cout]
    weight_parts[static_cast<size_t>(b)].noalias() = cols.transpose() * gy;
    const Matrix gcols = gy * weight_.transpose();
    col2im_add(gcols, in_channels_, g, grad_in.values.data() + b * in_channels_ * in_plane);
  });
  for (const Matrix& part : weight_parts) weight_grad_ += part;  // sample order: deterministic
  if (has_bias_) {
    for (int32_t b = 0; b < batch; ++b) {
      bias_grad_ += MapConst(grad_output.values.data() + b * out_channels_ * out_plane, out_channels_, out_plane)
                        .rowwise()
                        .sum()
                        .transpose();
    }
  }
  return grad_in;
}

}  // namespace evrace::nn
