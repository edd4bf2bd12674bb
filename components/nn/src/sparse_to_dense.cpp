// Scatter active sites into a zero-filled channel-major plane per sample, and gather back.

#include "evrace/nn/sparse_to_dense.hpp"

#include <stdexcept>

namespace evrace::nn {

Tensor SparseToDense::forward(const Tensor& input, const RunOptions& run) {
  require_sparse(input, -1, name_);
  const ActiveSet& sites = *input.sites;
  const int64_t plane = int64_t{sites.rows()} * sites.cols();
  Matrix dense = Matrix::Zero(sites.batch_size(), input.channels * plane);
  for (int32_t i = 0; i < sites.size(); ++i) {
    const Site& s = sites.sites()[i];
    const int64_t pixel = int64_t{s.row} * sites.cols() + s.col;
    for (int32_t c = 0; c < input.channels; ++c) {
      dense(s.batch, c * plane + pixel) = input.values(i, c);
    }
  }
  if (run.record) {
    Tensor layout = input;
    layout.values.resize(0, 0);
    saved_.push_back(std::move(layout));
  }
  if (sites.batch_size() == 0) {
    Tensor empty;
    empty.channels = input.channels;
    empty.rows = sites.rows();
    empty.cols = sites.cols();
    empty.values = std::move(dense);
    return empty;
  }
  return make_dense(std::move(dense), input.channels, sites.rows(), sites.cols());
}

Tensor SparseToDense::backward(const Tensor& grad_output, const RunOptions& /*run*/) {
  if (saved_.empty()) {
    throw std::logic_error(name_ + ": backward without a recorded forward");
  }
  Tensor layout = std::move(saved_.back());
  saved_.pop_back();
  const ActiveSet& sites = *layout.sites;
  const int64_t plane = int64_t{sites.rows()} * sites.cols();
  require_dense(grad_output, layout.channels * plane, name_ + " (gradient)");
  if (grad_output.values.rows() != sites.batch_size()) {
    throw std::invalid_argument(name_ + ": gradient has " +
                                std::to_string(grad_output.values.rows()) + " samples, forward had " +
                                std::to_string(sites.batch_size()));
  }
  Matrix grad(sites.size(), layout.channels);
  for (int32_t i = 0; i < sites.size(); ++i) {
    const Site& s = sites.sites()[i];
    const int64_t pixel = int64_t{s.row} * sites.cols() + s.col;
    for (int32_t c = 0; c < layout.channels; ++c) {
      grad(i, c) = grad_output.values(s.batch, c * plane + pixel);
    }
  }
  return make_sparse(layout.sites, std::move(grad));
}

}  // namespace evrace::nn
