// Dense to sparse: scan each sample's positions in (row, col) order, keep the non-zero ones.

#include "evrace/nn/dense_to_sparse.hpp"

#include <stdexcept>

namespace evrace::nn {

Tensor DenseToSparse::forward(const Tensor& input, const RunOptions& run) {
  if (input.is_sparse()) throw std::invalid_argument(name_ + ": expects a dense map, got a sparse tensor");
  require_dense(input, int64_t{input.channels} * input.rows * input.cols, name_);
  const int64_t plane = int64_t{input.rows} * input.cols;
  std::vector<Site> sites;
  std::vector<int64_t> source;  // (b * plane + pixel) of each site
  for (Eigen::Index b = 0; b < input.values.rows(); ++b)
    for (int64_t p = 0; p < plane; ++p) {
      bool any = false;
      for (int32_t c = 0; c < input.channels && !any; ++c) any = input.values(b, c * plane + p) != 0.0F;
      if (any) {
        sites.push_back({static_cast<int32_t>(b), static_cast<int32_t>(p / input.cols),
                         static_cast<int32_t>(p % input.cols)});
        source.push_back(b * plane + p);
      }
    }
  Matrix values(static_cast<Eigen::Index>(sites.size()), input.channels);
  for (size_t i = 0; i < source.size(); ++i) {
    const int64_t b = source[i] / plane, p = source[i] % plane;
    for (int32_t c = 0; c < input.channels; ++c)
      values(static_cast<Eigen::Index>(i), c) = input.values(b, c * plane + p);
  }
  ActiveSetPtr set = ActiveSet::create(input.rows, input.cols, static_cast<int32_t>(input.values.rows()),
                                       std::move(sites));
  if (run.record) saved_.push_back(set);
  return make_sparse(std::move(set), std::move(values));
}

Tensor DenseToSparse::backward(const Tensor& grad_output, const RunOptions& /*run*/) {
  if (saved_.empty()) throw std::logic_error(name_ + ": backward without a recorded forward");
  ActiveSetPtr set = std::move(saved_.back());
  saved_.pop_back();
  require_sparse(grad_output, -1, name_ + " (gradient)");
  if (grad_output.sites != set && grad_output.sites->sites() != set->sites()) {
    throw std::invalid_argument(name_ + ": gradient active set differs from the forward output");
  }
  const int64_t plane = int64_t{set->rows()} * set->cols();
  Tensor grad;
  grad.values = Matrix::Zero(set->batch_size(), grad_output.channels * plane);
  grad.channels = grad_output.channels;
  grad.rows = set->rows();
  grad.cols = set->cols();
  for (int32_t i = 0; i < set->size(); ++i) {
    const Site& s = set->sites()[i];
    const int64_t p = int64_t{s.row} * set->cols() + s.col;
    for (int32_t c = 0; c < grad_output.channels; ++c) grad.values(s.batch, c * plane + p) = grad_output.values(i, c);
  }
  return grad;
}

}  // namespace evrace::nn
