#pragma once
// The one value type that flows between layers, in one of two layouts:
//  - sparse: `sites` is set; values is [sites->size() x channels], row-major (one row per site,
//    in the active set's order), spatial size = the active set's plane;
//  - dense:  `sites` is null; values is [batch x channels*rows*cols], each row one sample
//    flattened channel-major (index c*rows*cols + row*cols + col); rows = cols = 1 for vectors.
// Gradients have the same layout (and share the active set) as the tensor they belong to.

#include <Eigen/Core>
#include <cstdint>
#include <string>

#include "evrace/nn/active_set.hpp"

namespace evrace::nn {

using Matrix = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct Tensor {
  ActiveSetPtr sites;
  Matrix values;
  int32_t channels = 0;
  int32_t rows = 0;
  int32_t cols = 0;

  bool is_sparse() const { return sites != nullptr; }
  int32_t batch_size() const;  // sparse: the active set's batch size; dense: values.rows()
};

// values must be [sites->size() x channels]; throws std::invalid_argument otherwise.
Tensor make_sparse(ActiveSetPtr sites, Matrix values);
// values must be [batch x channels*rows*cols]; throws std::invalid_argument otherwise.
Tensor make_dense(Matrix values, int32_t channels, int32_t rows, int32_t cols);

// A tensor of the same layout, shape and active set, filled with zeros.
Tensor zeros_like(const Tensor& t);
// The same, values left uninitialised (for a kernel that writes every value).
Tensor empty_like(const Tensor& t);

// Throws std::invalid_argument "<layer>: <what>" if t is not sparse with `channels` channels
// (channels < 0: any).
void require_sparse(const Tensor& t, int32_t channels, const std::string& layer);
void require_dense(const Tensor& t, int64_t features, const std::string& layer);
// Gradient must match the forward output's layout, shape and active set.
void require_same_shape(const Tensor& grad, const Tensor& like, const std::string& layer);

}  // namespace evrace::nn
