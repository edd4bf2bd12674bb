// Gather-GEMM-scatter over the rulebook's offsets, with two short cuts that keep the result
// a function of the shapes and the rulebook only (never of the thread count):
//  - a pair range whose input AND output indices are consecutive (always the submanifold centre
//    offset; whole rows of a full small plane) multiplies the rows in place, no copies;
//  - few input channels (block 1: Cin = 2): the 9 offsets are gathered side by side into one
//    [sites x 9*Cin] matrix (zeros where a neighbour is inactive) and multiplied by the whole
//    weight at once, one GEMM with K = 9*Cin instead of nine with K = Cin plus nine scatters;
//  - with the vector kernels (kernels.hpp) each offset is one row-pointer GEMM that reads the
//    input rows and adds into the output rows in place (row_gemm.hpp): no copies at all.

#include "rulebook_conv.hpp"

#include <algorithm>
#include <cstring>
#include <vector>

#include "evrace/nn/kernels.hpp"
#include "row_gemm.hpp"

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

// Both index lists strictly increase within an offset, so equal spans mean consecutive runs.
bool consecutive(const std::vector<int32_t>& a, const std::vector<int32_t>& b, size_t first, size_t last) {
  const auto span = static_cast<int32_t>(last - first - 1);
  return a[last - 1] - a[first] == span && b[last - 1] - b[first] == span;
}

// dst row j = src row idx[first + j] (row-major, `cols` floats per row, dst row stride `stride`).
void gather_rows(const float* src, Eigen::Index cols, const int32_t* idx, Eigen::Index m, float* dst,
                 Eigen::Index stride) {
  const auto bytes = static_cast<size_t>(cols) * sizeof(float);
  for (Eigen::Index j = 0; j < m; ++j) std::memcpy(dst + j * stride, src + Eigen::Index{idx[j]} * cols, bytes);
}

// acc row (idx[j] - lo) += product row j.
template <class Acc>
void scatter_add(Acc& acc, const Matrix& product, const int32_t* idx, Eigen::Index m, int64_t lo) {
  const Eigen::Index nc = acc.cols();
  for (Eigen::Index j = 0; j < m; ++j) {
    float* out = &acc(idx[j] - lo, 0);
    const float* p = product.data() + j * product.cols();
    for (Eigen::Index c = 0; c < nc; ++c) out[c] += p[c];
  }
}

// Per-offset GEMMs over the pairs of outputs (or inputs, for the input gradient) [lo, hi).
// `key` is the index list the chunk is selected by, `other` the one rows are read through;
// weight_of(k) is the [Cin_read x nc] matrix of offset k.
template <class Acc, class WeightOf>
void offset_gemms(const std::vector<int32_t>* key, const std::vector<int32_t>* other, const Matrix& src,
                  int64_t lo, int64_t hi, Acc& acc, const WeightOf& weight_of) {
  const Eigen::Index cin = src.cols();
  const Eigen::Index nc = acc.cols();
  // An index appears at most once per offset, so a chunk has at most kSitesPerTask pairs per
  // offset: one allocation per task.
  Matrix gathered(kSitesPerTask, cin);
  Matrix product(kSitesPerTask, nc);
  for (int k = 0; k < kKernelOffsets; ++k) {
    size_t first = 0, last = 0;
    pair_range(key[k], lo, hi, first, last);
    if (first == last) continue;
    const auto m = static_cast<Eigen::Index>(last - first);
    if (consecutive(key[k], other[k], first, last)) {
      acc.middleRows(key[k][first] - lo, m).noalias() += src.middleRows(other[k][first], m) * weight_of(k);
      continue;
    }
    gather_rows(src.data(), cin, other[k].data() + first, m, gathered.data(), cin);
    product.topRows(m).noalias() = gathered.topRows(m) * weight_of(k);
    scatter_add(acc, product, key[k].data() + first, m, lo);
  }
}

// The 9 offsets side by side: row (key - lo), columns [k*C, (k+1)*C) = src row `other`.
Matrix im2col(const std::vector<int32_t>* key, const std::vector<int32_t>* other, const Matrix& src, int64_t lo,
              int64_t hi) {
  const Eigen::Index c = src.cols();
  Matrix cols = Matrix::Zero(hi - lo, kKernelOffsets * c);
  for (int k = 0; k < kKernelOffsets; ++k) {
    size_t first = 0, last = 0;
    pair_range(key[k], lo, hi, first, last);
    for (size_t j = first; j < last; ++j) {
      std::memcpy(cols.data() + (key[k][j] - lo) * cols.cols() + k * c, src.data() + Eigen::Index{other[k][j]} * c,
                  static_cast<size_t>(c) * sizeof(float));
    }
  }
  return cols;
}

// The vector-kernel version of offset_gemms: rows through pointers, no copies. `weight_of(k)`
// is the pointer to offset k's [Cin_read x nc] block, row stride ldb.
template <class WeightOf>
void offset_row_gemms(const std::vector<int32_t>* key, const std::vector<int32_t>* other, const Matrix& src,
                      int64_t lo, int64_t hi, Matrix& dst, Eigen::Index c0, Eigen::Index nc, Eigen::Index ldb,
                      const WeightOf& weight_of) {
  const Eigen::Index cin = src.cols();
  const Eigen::Index ldc = dst.cols();
  const float* a_base = src.data();
  float* c_base = dst.data() + c0;
  const float* a_rows[kSitesPerTask];
  float* c_rows[kSitesPerTask];
  for (int k = 0; k < kKernelOffsets; ++k) {
    size_t first = 0, last = 0;
    pair_range(key[k], lo, hi, first, last);
    if (first == last) continue;
    const auto m = static_cast<Eigen::Index>(last - first);
    for (Eigen::Index j = 0; j < m; ++j) {
      a_rows[j] = a_base + Eigen::Index{other[k][first + static_cast<size_t>(j)]} * cin;
      c_rows[j] = c_base + Eigen::Index{key[k][first + static_cast<size_t>(j)]} * ldc;
    }
    row_gemm(m, cin, nc, a_rows, weight_of(k), ldb, c_rows);
  }
}

}  // namespace

Eigen::Index channel_block(int site_tasks, Eigen::Index channels) {
  return site_tasks < kFewSiteTasks && channels >= 2 * kChannelBlock ? kChannelBlock : channels;
}

bool use_im2col(Eigen::Index read_channels) { return read_channels <= kIm2colMaxChannels; }

void rulebook_conv_forward(const Rulebook& rules, const Matrix& in, const Matrix& weight,
                           const Matrix* bias, Matrix& out, ThreadPool* pool) {
  const Eigen::Index cin = in.cols();
  const Eigen::Index cout = weight.cols();
  out.resize(rules.n_out, cout);
  const int site_tasks = chunk_count(rules.n_out, kSitesPerTask);
  const Eigen::Index block = channel_block(site_tasks, cout);
  const int channel_tasks = chunk_count(cout, block);
  const bool fused = use_im2col(cin);
  const bool vector = vector_kernels_active();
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
    if (fused) {
      acc.noalias() += im2col(rules.out_idx.data(), rules.in_idx.data(), in, lo, hi) * weight.middleCols(c0, nc);
      return;
    }
    if (vector && nc % 8 == 0) {
      offset_row_gemms(rules.out_idx.data(), rules.in_idx.data(), in, lo, hi, out, c0, nc, cout,
                       [&](int k) { return weight.data() + k * cin * cout + c0; });
      return;
    }
    offset_gemms(rules.out_idx.data(), rules.in_idx.data(), in, lo, hi, acc,
                 [&](int k) { return weight.block(k * cin, c0, cin, nc); });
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
  const bool fused = use_im2col(cout);
  const bool vector = vector_kernels_active();
  // For the fused and the vector paths: block k of rows = W[k]^T ([9*Cout x Cin]).
  Matrix weight_t;
  if (fused || vector) {
    weight_t.resize(kKernelOffsets * cout, cin);
    for (int k = 0; k < kKernelOffsets; ++k) weight_t.middleRows(k * cout, cout) = weight.middleRows(k * cin, cin).transpose();
  }
  parallel_for(pool, site_tasks * channel_tasks, [&](int task) {
    const int64_t lo = (task / channel_tasks) * kSitesPerTask;
    const int64_t hi = std::min<int64_t>(lo + kSitesPerTask, rules.n_in);
    const Eigen::Index c0 = (task % channel_tasks) * block;
    const Eigen::Index nc = std::min(block, cin - c0);
    auto acc = grad_in.block(lo, c0, hi - lo, nc);
    acc.setZero();
    if (fused) {
      acc.noalias() += im2col(rules.in_idx.data(), rules.out_idx.data(), grad_out, lo, hi) * weight_t.middleCols(c0, nc);
      return;
    }
    if (vector && nc % 8 == 0) {
      offset_row_gemms(rules.in_idx.data(), rules.out_idx.data(), grad_out, lo, hi, grad_in, c0, nc, cin,
                       [&](int k) { return weight_t.data() + k * cout * cin + c0; });
      return;
    }
    offset_gemms(rules.in_idx.data(), rules.out_idx.data(), grad_out, lo, hi, acc,
                 [&](int k) { return weight.block(k * cin + c0, 0, nc, cout).transpose(); });
  });
}

void rulebook_conv_backward_weight(const Rulebook& rules, const Matrix& in,
                                   const Matrix& grad_out, Matrix& grad_weight, ThreadPool* pool) {
  const Eigen::Index cin = in.cols();
  const Eigen::Index cout = grad_out.cols();
  const bool vector = vector_kernels_active() && cout % 8 == 0;
  // One task per offset; its pairs go through cache-sized blocks in a fixed order (the vector
  // kernel takes all of an offset's pairs in one call: rows through pointers, no copies).
  parallel_for(pool, kKernelOffsets, [&](int k) {
    const auto pairs = static_cast<Eigen::Index>(rules.in_idx[k].size());
    if (pairs == 0) return;
    if (vector) {
      std::vector<const float*> a_rows(static_cast<size_t>(pairs));
      std::vector<const float*> b_rows(static_cast<size_t>(pairs));
      for (size_t j = 0; j < a_rows.size(); ++j) {
        a_rows[j] = in.data() + Eigen::Index{rules.in_idx[k][j]} * cin;
        b_rows[j] = grad_out.data() + Eigen::Index{rules.out_idx[k][j]} * cout;
      }
      row_gemm_at(pairs, cin, cout, a_rows.data(), b_rows.data(), grad_weight.data() + k * cin * cout, cout);
      return;
    }
    const Eigen::Index block = std::min<Eigen::Index>(pairs, kSitesPerTask);
    Matrix gathered_in(block, cin);
    Matrix gathered_grad(block, cout);
    auto dw = grad_weight.middleRows(k * cin, cin);
    for (Eigen::Index first = 0; first < pairs; first += block) {
      const Eigen::Index m = std::min(block, pairs - first);
      const auto f = static_cast<size_t>(first);
      if (consecutive(rules.in_idx[k], rules.out_idx[k], f, f + static_cast<size_t>(m))) {
        dw.noalias() += in.middleRows(rules.in_idx[k][f], m).transpose() * grad_out.middleRows(rules.out_idx[k][f], m);
        continue;
      }
      gather_rows(in.data(), cin, rules.in_idx[k].data() + first, m, gathered_in.data(), cin);
      gather_rows(grad_out.data(), cout, rules.out_idx[k].data() + first, m, gathered_grad.data(), cout);
      dw.noalias() += gathered_in.topRows(m).transpose() * gathered_grad.topRows(m);
    }
  });
}

}  // namespace evrace::nn::detail
