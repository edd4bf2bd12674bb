// The recurrent detector on full dense planes (one pixel-major [rows*cols x C] map and a mask
// per lane), masked to the sparse path's active sets after every layer.

#include "evrace/nn/masked_dense_path.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "evrace/nn/batch_norm_relu.hpp"
#include "evrace/nn/kernels.hpp"
#include "evrace/nn/sparse_max_pool3x3s2.hpp"
#include "evrace/nn/strided_conv3x3.hpp"
#include "evrace/nn/submanifold_conv3x3.hpp"
#include "row_gemm.hpp"

namespace evrace::nn {

namespace {

struct Plane {
  int32_t rows = 0;
  int32_t cols = 0;
  Matrix values;              // [rows*cols x C], row = pixel row*cols + col
  std::vector<uint8_t> mask;  // 1 = active site
};

constexpr Eigen::Index kPixelsPerTask = 2048;

void add_work(DensePathStats* stats, double multiply_adds) {
  if (stats != nullptr) stats->multiply_adds += multiply_adds;
}

void zero_inactive(Plane& p) {
  for (size_t i = 0; i < p.mask.size(); ++i) {
    if (p.mask[i] == 0) p.values.row(static_cast<Eigen::Index>(i)).setZero();
  }
}

// 3x3 convolution with zero padding at EVERY pixel, then zeroed outside the mask. The map is
// padded by one pixel on each side, so offset (dr, dc) is the row shift dr*(cols+2)+dc and each
// offset is one GEMM over a contiguous range of padded pixels (border outputs are discarded).
Matrix conv_same(const Plane& x, const Matrix& weight, const Matrix* bias, ThreadPool* pool,
                 DensePathStats* stats) {
  const Eigen::Index pc = x.cols + 2;
  const Eigen::Index cin = x.values.cols();
  const Eigen::Index cout = weight.cols();
  Matrix padded = Matrix::Zero((x.rows + 2) * pc, cin);
  for (int32_t r = 0; r < x.rows; ++r) {
    padded.middleRows((r + 1) * pc + 1, x.cols) = x.values.middleRows(Eigen::Index{r} * x.cols, x.cols);
  }
  const Eigen::Index first = pc + 1;  // padded index of pixel (0, 0)
  const Eigen::Index span = padded.rows() - 2 * first;
  Matrix computed(span, cout);
  parallel_for(pool, chunk_count(span, kPixelsPerTask), [&](int task) {
    const Eigen::Index lo = task * kPixelsPerTask;
    const Eigen::Index n = std::min(kPixelsPerTask, span - lo);
    auto acc = computed.middleRows(lo, n);
    if (bias != nullptr) {
      acc.rowwise() = bias->row(0);
    } else {
      acc.setZero();
    }
    const bool vector = vector_kernels_active() && cout % 8 == 0;
    std::vector<const float*> a_rows(vector ? static_cast<size_t>(n) : 0);
    std::vector<float*> c_rows(a_rows.size());
    for (Eigen::Index j = 0; j < static_cast<Eigen::Index>(c_rows.size()); ++j) c_rows[j] = &computed(lo + j, 0);
    for (int k = 0; k < kKernelOffsets; ++k) {
      const Eigen::Index shift = (k / 3 - 1) * pc + (k % 3 - 1);
      if (vector) {
        for (Eigen::Index j = 0; j < n; ++j) a_rows[j] = &padded(first + lo + shift + j, 0);
        detail::row_gemm(n, cin, cout, a_rows.data(), weight.data() + k * cin * cout, cout, c_rows.data());
      } else {
        acc.noalias() += padded.middleRows(first + lo + shift, n) * weight.middleRows(k * cin, cin);
      }
    }
  });
  add_work(stats, static_cast<double>(Eigen::Index{x.rows} * x.cols * kKernelOffsets * cin * cout));
  Matrix out = Matrix::Zero(x.values.rows(), cout);
  for (int32_t r = 0; r < x.rows; ++r) {
    for (int32_t c = 0; c < x.cols; ++c) {
      const Eigen::Index i = Eigen::Index{r} * x.cols + c;
      if (x.mask[static_cast<size_t>(i)] != 0) out.row(i) = computed.row((r + 1) * pc + c + 1 - first);
    }
  }
  return out;
}

// The 3x3 stride-2 output plane and its mask (active iff any input of the window is).
Plane stride2_plane(const Plane& x, Eigen::Index channels) {
  Plane out;
  out.rows = (x.rows - 3) / 2 + 1;
  out.cols = (x.cols - 3) / 2 + 1;
  out.values = Matrix::Zero(Eigen::Index{out.rows} * out.cols, channels);
  out.mask.assign(static_cast<size_t>(out.rows) * out.cols, 0);
  for (int32_t r = 0; r < out.rows; ++r)
    for (int32_t c = 0; c < out.cols; ++c)
      for (int k = 0; k < kKernelOffsets; ++k)
        if (x.mask[static_cast<size_t>((2 * r + k / 3) * x.cols + 2 * c + k % 3)] != 0)
          out.mask[static_cast<size_t>(r * out.cols + c)] = 1;
  return out;
}

Plane conv_stride2(const Plane& x, const Matrix& weight, ThreadPool* pool, DensePathStats* stats) {
  const Eigen::Index cin = x.values.cols();
  Plane out = stride2_plane(x, weight.cols());
  const Eigen::Index n = out.values.rows();
  parallel_for(pool, chunk_count(n, kPixelsPerTask), [&](int task) {
    const Eigen::Index lo = task * kPixelsPerTask;
    const Eigen::Index m = std::min(kPixelsPerTask, n - lo);
    const Eigen::Index cout = weight.cols();
    const bool vector = vector_kernels_active() && cout % 8 == 0;
    Matrix gathered(m, cin);
    std::vector<const float*> a_rows(static_cast<size_t>(m));
    std::vector<float*> c_rows(static_cast<size_t>(m));
    for (Eigen::Index j = 0; j < m; ++j) c_rows[j] = &out.values(lo + j, 0);
    for (int k = 0; k < kKernelOffsets; ++k) {
      for (Eigen::Index j = 0; j < m; ++j) {
        const Eigen::Index o = lo + j;
        const Eigen::Index r = o / out.cols;
        const Eigen::Index c = o % out.cols;
        const Eigen::Index i = (2 * r + k / 3) * x.cols + 2 * c + k % 3;
        if (vector) {
          a_rows[j] = &x.values(i, 0);
        } else {
          gathered.row(j) = x.values.row(i);
        }
      }
      if (vector) {
        detail::row_gemm(m, cin, cout, a_rows.data(), weight.data() + k * cin * cout, cout, c_rows.data());
      } else {
        out.values.middleRows(lo, m).noalias() += gathered * weight.middleRows(k * cin, cin);
      }
    }
  });
  add_work(stats, static_cast<double>(n * kKernelOffsets * cin * weight.cols()));
  zero_inactive(out);
  return out;
}

// Dense max over all 9 inputs of the zero-filled map: the inputs come out of a ReLU (>= 0), so
// this equals the max over the active inputs.
Plane max_pool(const Plane& x) {
  Plane out = stride2_plane(x, x.values.cols());
  for (int32_t r = 0; r < out.rows; ++r) {
    for (int32_t c = 0; c < out.cols; ++c) {
      auto o = out.values.row(Eigen::Index{r} * out.cols + c);
      o = x.values.row((2 * r) * x.cols + 2 * c);
      for (int k = 1; k < kKernelOffsets; ++k) {
        o = o.cwiseMax(x.values.row((2 * r + k / 3) * x.cols + 2 * c + k % 3));
      }
    }
  }
  zero_inactive(out);
  return out;
}

// Evaluation-mode batch norm + ReLU with the same arithmetic as BatchNormReLU::forward.
void batch_norm_relu(Plane& x, BatchNormReLU& bn) {
  const int32_t channels = bn.channels();
  Eigen::RowVectorXf mean(channels);
  Eigen::RowVectorXf inv_std(channels);
  for (int32_t c = 0; c < channels; ++c) {
    mean[c] = bn.running_mean()(0, c);
    inv_std[c] = static_cast<float>(1.0 / std::sqrt(static_cast<double>(bn.running_var()(0, c)) + BatchNormReLU::kEps));
  }
  const Matrix normalised = (x.values.rowwise() - mean).array().rowwise() * inv_std.array();
  x.values = ((normalised.array().rowwise() * bn.gamma().row(0).array()).rowwise() + bn.beta().row(0).array())
                 .max(0.0F)
                 .matrix();
  zero_inactive(x);
}

Matrix sigmoid(const Matrix& m) { return (1.0F + (-m.array()).exp()).inverse().matrix(); }

Plane concat(const Plane& a, const Matrix& b_values, const std::vector<uint8_t>& mask) {
  Plane out;
  out.rows = a.rows;
  out.cols = a.cols;
  out.values.resize(a.values.rows(), a.values.cols() + b_values.cols());
  out.values << a.values, b_values;
  out.mask = mask;
  return out;
}

// SPEC.md section 3 ConvGRU on the union of the masks of x and h.
Plane gru_step(ConvGRU& gru, const Plane& x, const Plane& h, ThreadPool* pool, DensePathStats* stats) {
  std::vector<uint8_t> mask(x.mask.size());
  for (size_t i = 0; i < mask.size(); ++i) mask[i] = static_cast<uint8_t>((x.mask[i] | h.mask[i]) != 0 ? 1 : 0);
  const Plane xh = concat(x, h.values, mask);
  const Matrix z = sigmoid(conv_same(xh, gru.update_gate().weight(), &gru.update_gate().bias(), pool, stats));
  const Matrix r = sigmoid(conv_same(xh, gru.reset_gate().weight(), &gru.reset_gate().bias(), pool, stats));
  const Plane xrh = concat(x, r.cwiseProduct(h.values), mask);
  const Matrix c =
      conv_same(xrh, gru.candidate().weight(), &gru.candidate().bias(), pool, stats).array().tanh().matrix();
  Plane out;
  out.rows = x.rows;
  out.cols = x.cols;
  out.mask = mask;
  out.values = h.values + z.cwiseProduct(c - h.values);
  zero_inactive(out);
  return out;
}

// Lane `lane` of a sparse tensor as a dense plane (zeros and mask 0 at inactive pixels).
Plane lane_plane(const Tensor& t, int32_t lane, int32_t rows, int32_t cols, Eigen::Index channels) {
  Plane p;
  p.rows = rows;
  p.cols = cols;
  p.values = Matrix::Zero(Eigen::Index{rows} * cols, channels);
  p.mask.assign(static_cast<size_t>(rows) * cols, 0);
  if (t.sites == nullptr) return p;
  for (int32_t i = 0; i < t.sites->size(); ++i) {
    const Site& s = t.sites->sites()[static_cast<size_t>(i)];
    if (s.batch != lane) continue;
    const Eigen::Index pixel = Eigen::Index{s.row} * cols + s.col;
    p.values.row(pixel) = t.values.row(i);
    p.mask[static_cast<size_t>(pixel)] = 1;
  }
  return p;
}

// The lanes' planes back into one sparse tensor (sites in batch, row, col order).
Tensor to_sparse(const std::vector<Plane>& lanes, Eigen::Index channels) {
  std::vector<Site> sites;
  std::vector<Eigen::Index> rows;
  for (size_t b = 0; b < lanes.size(); ++b) {
    const Plane& p = lanes[b];
    for (int32_t r = 0; r < p.rows; ++r)
      for (int32_t c = 0; c < p.cols; ++c)
        if (p.mask[static_cast<size_t>(r * p.cols + c)] != 0) sites.push_back({static_cast<int32_t>(b), r, c});
  }
  Matrix values(static_cast<Eigen::Index>(sites.size()), channels);
  for (size_t i = 0; i < sites.size(); ++i) {
    const Plane& p = lanes[static_cast<size_t>(sites[i].batch)];
    values.row(static_cast<Eigen::Index>(i)) = p.values.row(Eigen::Index{sites[i].row} * p.cols + sites[i].col);
  }
  const int32_t rows_n = lanes.front().rows;
  const int32_t cols_n = lanes.front().cols;
  Tensor t = make_sparse(ActiveSet::create(rows_n, cols_n, static_cast<int32_t>(lanes.size()), std::move(sites)),
                         std::move(values));
  t.channels = static_cast<int32_t>(channels);
  return t;
}

Plane run_backbone(Sequential& backbone, Plane x, ThreadPool* pool, DensePathStats* stats) {
  for (const auto& layer : backbone.layers()) {
    if (auto* conv = dynamic_cast<SubmanifoldConv3x3*>(layer.get())) {
      x.values = conv_same(x, conv->weight(), conv->has_bias() ? &conv->bias() : nullptr, pool, stats);
    } else if (auto* bn = dynamic_cast<BatchNormReLU*>(layer.get())) {
      batch_norm_relu(x, *bn);
    } else if (dynamic_cast<SparseMaxPool3x3s2*>(layer.get()) != nullptr) {
      x = max_pool(x);
    } else if (auto* strided = dynamic_cast<StridedConv3x3*>(layer.get())) {
      if (strided->has_bias()) throw std::logic_error("dense path: reduce conv with bias is not supported");
      x = conv_stride2(x, strided->weight(), pool, stats);
    } else {
      throw std::logic_error("dense path: no dense version of layer " + layer->name());
    }
  }
  return x;
}

}  // namespace

Tensor masked_dense_forward(RecurrentDetector& model, const Tensor& input, RecurrentState& state,
                            const RunOptions& run, DensePathStats* stats) {
  if (run.training || run.record) {
    throw std::invalid_argument("dense path: inference only (run.training and run.record must be off)");
  }
  const ModelConfig& config = model.config();
  require_sparse(input, config.input_channels, "dense path (input)");
  if (input.rows != config.rows || input.cols != config.cols) {
    throw std::invalid_argument("dense path: input plane " + std::to_string(input.rows) + " x " +
                                std::to_string(input.cols) + ", model plane " + std::to_string(config.rows) +
                                " x " + std::to_string(config.cols));
  }
  const int32_t batch = input.sites->batch_size();
  const int32_t grid_rows = config.grid_rows();
  const int32_t grid_cols = config.grid_cols();
  const int32_t hidden = config.reduce_channels;
  if (!state.empty() && (state.h.sites->batch_size() != batch || state.h.rows != grid_rows ||
                         state.h.cols != grid_cols || state.h.channels != hidden)) {
    throw std::invalid_argument("dense path: state has " + std::to_string(state.h.sites->batch_size()) +
                                " lanes on " + std::to_string(state.h.rows) + " x " + std::to_string(state.h.cols) +
                                ", input has " + std::to_string(batch) + " lanes");
  }
  if (batch == 0) {
    throw std::invalid_argument("dense path: input has no lanes");
  }
  std::vector<Plane> next(static_cast<size_t>(batch));
  for (int32_t b = 0; b < batch; ++b) {
    const Plane x = run_backbone(model.backbone(), lane_plane(input, b, config.rows, config.cols, config.input_channels),
                                 run.pool, stats);
    const Plane h = lane_plane(state.h, b, grid_rows, grid_cols, hidden);
    next[static_cast<size_t>(b)] = gru_step(model.gru(), x, h, run.pool, stats);
  }
  state.h = to_sparse(next, hidden);
  const double flat = static_cast<double>(hidden) * grid_rows * grid_cols;
  add_work(stats, batch * (flat * config.hidden_features + static_cast<double>(config.hidden_features) * config.outputs()));
  return model.head().forward(state.h, run);
}

}  // namespace evrace::nn
