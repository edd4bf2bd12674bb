// Tensor constructors and the shape checks every layer runs on its inputs.

#include "evrace/nn/tensor.hpp"

#include <stdexcept>

namespace evrace::nn {

namespace {

std::string shape_of(const Tensor& t) {
  if (t.is_sparse()) {
    return "sparse " + std::to_string(t.sites->size()) + " sites x " + std::to_string(t.channels) +
           " channels in " + std::to_string(t.rows) + " x " + std::to_string(t.cols);
  }
  return "dense " + std::to_string(t.values.rows()) + " x " + std::to_string(t.channels) + " x " +
         std::to_string(t.rows) + " x " + std::to_string(t.cols);
}

}  // namespace

int32_t Tensor::batch_size() const {
  return is_sparse() ? sites->batch_size() : static_cast<int32_t>(values.rows());
}

Tensor make_sparse(ActiveSetPtr sites, Matrix values) {
  if (!sites) {
    throw std::invalid_argument("sparse tensor: no active set");
  }
  if (values.rows() != sites->size()) {
    throw std::invalid_argument("sparse tensor: " + std::to_string(values.rows()) +
                                " feature rows for " + std::to_string(sites->size()) + " sites");
  }
  Tensor t;
  t.channels = static_cast<int32_t>(values.cols());
  t.rows = sites->rows();
  t.cols = sites->cols();
  t.sites = std::move(sites);
  t.values = std::move(values);
  return t;
}

Tensor make_dense(Matrix values, int32_t channels, int32_t rows, int32_t cols) {
  if (channels <= 0 || rows <= 0 || cols <= 0 ||
      values.cols() != int64_t{channels} * rows * cols) {
    throw std::invalid_argument("dense tensor: " + std::to_string(values.cols()) +
                                " values per sample for shape " + std::to_string(channels) +
                                " x " + std::to_string(rows) + " x " + std::to_string(cols));
  }
  Tensor t;
  t.values = std::move(values);
  t.channels = channels;
  t.rows = rows;
  t.cols = cols;
  return t;
}

Tensor empty_like(const Tensor& t) {
  Tensor e;
  e.sites = t.sites;
  e.values.resize(t.values.rows(), t.values.cols());
  e.channels = t.channels;
  e.rows = t.rows;
  e.cols = t.cols;
  return e;
}

Tensor zeros_like(const Tensor& t) {
  Tensor z = empty_like(t);
  z.values.setZero();
  return z;
}

void require_sparse(const Tensor& t, int32_t channels, const std::string& layer) {
  if (!t.is_sparse()) {
    throw std::invalid_argument(layer + ": needs a sparse input, got " + shape_of(t));
  }
  if (channels >= 0 && t.channels != channels) {
    throw std::invalid_argument(layer + ": needs " + std::to_string(channels) +
                                " input channels, got " + shape_of(t));
  }
  if (t.values.rows() != t.sites->size() || t.values.cols() != t.channels) {
    throw std::invalid_argument(layer + ": values are " + std::to_string(t.values.rows()) + " x " +
                                std::to_string(t.values.cols()) + " for " + shape_of(t));
  }
}

void require_dense(const Tensor& t, int64_t features, const std::string& layer) {
  if (t.is_sparse()) {
    throw std::invalid_argument(layer + ": needs a dense input, got " + shape_of(t));
  }
  if (features >= 0 && t.values.cols() != features) {
    throw std::invalid_argument(layer + ": needs " + std::to_string(features) +
                                " features per sample, got " + shape_of(t));
  }
}

void require_same_shape(const Tensor& grad, const Tensor& like, const std::string& layer) {
  const bool same_sites = grad.sites == like.sites ||
                          (grad.sites && like.sites && grad.sites->sites() == like.sites->sites());
  if (!same_sites || grad.values.rows() != like.values.rows() ||
      grad.values.cols() != like.values.cols()) {
    throw std::invalid_argument(layer + ": gradient " + shape_of(grad) +
                                " does not match the forward output " + shape_of(like));
  }
}

}  // namespace evrace::nn
