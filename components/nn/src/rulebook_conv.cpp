// Gather-GEMM-scatter over the rulebook's offsets.

#include "rulebook_conv.hpp"

#include <algorithm>

namespace evrace::nn::detail {

namespace {

// Pairs [first, last) of one offset whose index (in `sorted`) lies in [lo, hi).
void pair_range(const std::vector<int32_t>& sorted, int64_t lo, int64_t hi, size_t& first,
                size_t& last) {
  first = static_cast<size_t>(std::lower_bound(sorted.begin(), sorted.end(), lo) - sorted.begin());
  last = static_cast<size_t>(std::lower_bound(sorted.begin() + static_cast<std::ptrdiff_t>(first),
                                              sorted.end(), hi) -
                             sorted.begin());
}

}  // namespace

Eigen::Index channel_block(int site_tasks, Eigen::Index channels) {
  return site_tasks < kFewSiteTasks && channels >= 2 * kChannelBlock ? kChannelBlock : channels;
}

void rulebook_conv_forward(const Rulebook& rules, const Matrix& in, const Matrix& weight,
                           const Matrix* bias, Matrix& out, ThreadPool* pool) {
  const Eigen::Index cin = in.cols();
  const Eigen::Index cout = weight.cols();
  out.resize(rules.n_out, cout);
  const int site_tasks = chunk_count(rules.n_out, kSitesPerTask);
  const Eigen::Index block = channel_block(site_tasks, cout);
  const int channel_tasks = chunk_count(cout, block);
  parallel_for(pool, site_tasks * channel_tasks, [&](int task) {
    const int64_t lo = (task / channel_tasks) * kSitesPerTask;
    const int64_t hi = std::min<int64_t>(lo + kSitesPerTask, rules.n_out);
    const Eigen::Index c0 = (task % channel_tasks) * block;
    const Eigen::Index nc = std::min(block, cout - c0);
    auto acc = out.block(lo, c0, hi - lo, nc);
    if (bias != nullptr) {
      acc.rowwise() = bias->row(0).segment(c0, nc);
    } else {
      acc.setZero();
    }
    // An output appears at most once per offset, so a chunk has at most kSitesPerTask pairs
    // per offset: one allocation per task.
    Matrix gathered(kSitesPerTask, cin);
    Matrix product(kSitesPerTask, nc);
    for (int k = 0; k < kKernelOffsets; ++k) {
      size_t first = 0, last = 0;
      pair_range(rules.out_idx[k], lo, hi, first, last);
      if (first == last) continue;
      const auto m = static_cast<Eigen::Index>(last - first);
      for (Eigen::Index j = 0; j < m; ++j) {
        gathered.row(j) = in.row(rules.in_idx[k][first + j]);
      }
      product.topRows(m).noalias() = gathered.topRows(m) * weight.block(k * cin, c0, cin, nc);
      for (Eigen::Index j = 0; j < m; ++j) {
        acc.row(rules.out_idx[k][first + j] - lo) += product.row(j);
      }
    }
  });
}

void rulebook_conv_backward_input(const Rulebook& rules, const Matrix& grad_out,
                                  const Matrix& weight, Matrix& grad_in, ThreadPool* pool) {
  const Eigen::Index cout = grad_out.cols();
  const Eigen::Index cin = weight.rows() / kKernelOffsets;
  grad_in.resize(rules.n_in, cin);
  const int site_tasks = chunk_count(rules.n_in, kSitesPerTask);
  const Eigen::Index block = channel_block(site_tasks, cin);
  const int channel_tasks = chunk_count(cin, block);
  parallel_for(pool, site_tasks * channel_tasks, [&](int task) {
    const int64_t lo = (task / channel_tasks) * kSitesPerTask;
    const int64_t hi = std::min<int64_t>(lo + kSitesPerTask, rules.n_in);
    const Eigen::Index c0 = (task % channel_tasks) * block;
    const Eigen::Index nc = std::min(block, cin - c0);
    auto acc = grad_in.block(lo, c0, hi - lo, nc);
    acc.setZero();
    // An input appears at most once per offset (see the forward).
    Matrix gathered(kSitesPerTask, cout);
    Matrix product(kSitesPerTask, nc);
    for (int k = 0; k < kKernelOffsets; ++k) {
      size_t first = 0, last = 0;
      pair_range(rules.in_idx[k], lo, hi, first, last);
      if (first == last) continue;
      const auto m = static_cast<Eigen::Index>(last - first);
      for (Eigen::Index j = 0; j < m; ++j) {
        gathered.row(j) = grad_out.row(rules.out_idx[k][first + j]);
      }
      product.topRows(m).noalias() =
          gathered.topRows(m) * weight.block(k * cin + c0, 0, nc, cout).transpose();
      for (Eigen::Index j = 0; j < m; ++j) {
        acc.row(rules.in_idx[k][first + j] - lo) += product.row(j);
      }
    }
  });
}

void rulebook_conv_backward_weight(const Rulebook& rules, const Matrix& in,
                                   const Matrix& grad_out, Matrix& grad_weight, ThreadPool* pool) {
  const Eigen::Index cin = in.cols();
  const Eigen::Index cout = grad_out.cols();
  // One task per offset; its pairs go through cache-sized blocks in a fixed order.
  parallel_for(pool, kKernelOffsets, [&](int k) {
    const auto pairs = static_cast<Eigen::Index>(rules.in_idx[k].size());
    if (pairs == 0) return;
    const Eigen::Index block = std::min<Eigen::Index>(pairs, kSitesPerTask);
    Matrix gathered_in(block, cin);
    Matrix gathered_grad(block, cout);
    auto dw = grad_weight.middleRows(k * cin, cin);
    for (Eigen::Index first = 0; first < pairs; first += block) {
      const Eigen::Index m = std::min(block, pairs - first);
      for (Eigen::Index j = 0; j < m; ++j) {
        gathered_in.row(j) = in.row(rules.in_idx[k][first + j]);
        gathered_grad.row(j) = grad_out.row(rules.out_idx[k][first + j]);
      }
      dw.noalias() += gathered_in.topRows(m).transpose() * gathered_grad.topRows(m);
    }
  });
}

}  // namespace evrace::nn::detail
