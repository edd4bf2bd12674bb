// Max over the active inputs of each stride-2 window, with the argmax kept for backward.

#include "evrace/nn/sparse_max_pool3x3s2.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <vector>

#include "rulebook_conv.hpp"

namespace evrace::nn {

Tensor SparseMaxPool3x3s2::forward(const Tensor& input, const RunOptions& run) {
  require_sparse(input, -1, name_);
  const Downsample& down = input.sites->downsample();
  const Rulebook& rules = down.rules;
  const Eigen::Index channels = input.channels;
  Matrix out = Matrix::Constant(rules.n_out, channels, -std::numeric_limits<float>::infinity());
  // The argmax is kept only for a recorded forward (backward needs it).
  IndexMatrix argmax;
  if (run.record) argmax = IndexMatrix::Constant(rules.n_out, channels, -1);
  // Offsets in order, strict '>' : the first maximal input in offset order wins. Each output row
  // belongs to one chunk, so chunks write disjoint rows.
  const int tasks = chunk_count(rules.n_out, detail::kSitesPerTask);
  parallel_for(run.pool, tasks, [&](int task) {
    const int64_t lo = task * detail::kSitesPerTask;
    const int64_t hi = std::min<int64_t>(lo + detail::kSitesPerTask, rules.n_out);
    for (int k = 0; k < kKernelOffsets; ++k) {
      const std::vector<int32_t>& outs = rules.out_idx[k];
      auto first = std::lower_bound(outs.begin(), outs.end(), lo);
      auto last = std::lower_bound(first, outs.end(), hi);
      for (auto it = first; it != last; ++it) {
        const int32_t o = *it;
        const int32_t i = rules.in_idx[k][static_cast<size_t>(it - outs.begin())];
        const float* in_row = input.values.data() + Eigen::Index{i} * channels;
        float* out_row = out.data() + Eigen::Index{o} * channels;
        if (run.record) {
          int32_t* arg_row = argmax.data() + Eigen::Index{o} * channels;
          for (Eigen::Index c = 0; c < channels; ++c) {
            // Without a branch (which input wins is data-dependent: a branch mispredicts): the
            // argmax by a bit mask, the maximum as "v > m ? v : m" (one maxss).
            const float v = in_row[c], m = out_row[c];
            const int32_t wins = -static_cast<int32_t>(v > m);
            out_row[c] = v > m ? v : m;
            arg_row[c] = (i & wins) | (arg_row[c] & ~wins);
          }
        } else {
          for (Eigen::Index c = 0; c < channels; ++c) out_row[c] = in_row[c] > out_row[c] ? in_row[c] : out_row[c];
        }
      }
    }
  });
  // Only inputs that are all NaN or -inf leave a window's output unset (-inf, no argmax): use the
  // window's first input in offset order, so the output is that value and backward stays well
  // defined. (Rare: checked once over the outputs before walking the pairs.)
  const float unset_value = -std::numeric_limits<float>::infinity();
  const bool any_unset = run.record ? (argmax.array() < 0).any() : (out.array() == unset_value).any();
  std::vector<uint8_t> fixed;  // inference: outputs already given their first input
  if (any_unset && !run.record) fixed.assign(static_cast<size_t>(out.size()), 0);
  for (int k = 0; any_unset && k < kKernelOffsets; ++k) {
    for (size_t j = 0; j < rules.out_idx[k].size(); ++j) {
      const int32_t o = rules.out_idx[k][j];
      for (Eigen::Index c = 0; c < channels; ++c) {
        const size_t at = static_cast<size_t>(Eigen::Index{o} * channels + c);
        const bool unset = run.record ? argmax(o, c) < 0 : (fixed[at] == 0 && out(o, c) == unset_value);
        if (unset) {
          if (run.record) {
            argmax(o, c) = rules.in_idx[k][j];
          } else {
            fixed[at] = 1;
          }
          out(o, c) = input.values(rules.in_idx[k][j], c);
        }
      }
    }
  }
  if (run.record) {
    saved_.push_back({input.sites, down.output, std::move(argmax)});
  }
  return make_sparse(down.output, std::move(out));
}

Tensor SparseMaxPool3x3s2::backward(const Tensor& grad_output, const RunOptions& /*run*/) {
  if (saved_.empty()) {
    throw std::logic_error(name_ + ": backward without a recorded forward");
  }
  Saved saved = std::move(saved_.back());
  saved_.pop_back();
  require_sparse(grad_output, static_cast<int32_t>(saved.argmax.cols()), name_ + " (gradient)");
  if (grad_output.sites != saved.output_sites &&
      grad_output.sites->sites() != saved.output_sites->sites()) {
    throw std::invalid_argument(name_ + ": gradient active set differs from the forward output");
  }
  // Serial in output order: an input can be the max of up to four outputs.
  Matrix grad_in = Matrix::Zero(saved.input_sites->size(), saved.argmax.cols());
  for (Eigen::Index o = 0; o < saved.argmax.rows(); ++o) {
    for (Eigen::Index c = 0; c < saved.argmax.cols(); ++c) {
      grad_in(saved.argmax(o, c), c) += grad_output.values(o, c);
    }
  }
  return make_sparse(saved.input_sites, std::move(grad_in));
}

}  // namespace evrace::nn
