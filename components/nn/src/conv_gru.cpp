// ConvGRU step and its backward through the three gate convolutions.

#include "evrace/nn/conv_gru.hpp"

#include <Eigen/QR>
#include <stdexcept>

namespace evrace::nn {

namespace {

// Index of each site of `part` in `whole` (part's sites are a subset of whole's).
std::vector<int32_t> indices_in(const ActiveSet& part, const ActiveSet& whole) {
  std::vector<int32_t> idx(static_cast<size_t>(part.size()));
  for (int32_t i = 0; i < part.size(); ++i) {
    const Site& s = part.sites()[i];
    idx[i] = whole.find(s.batch, s.row, s.col);
  }
  return idx;
}

Matrix scatter_rows(const Matrix& values, const std::vector<int32_t>& idx, Eigen::Index rows) {
  Matrix out = Matrix::Zero(rows, values.cols());
  for (size_t i = 0; i < idx.size(); ++i) out.row(idx[i]) = values.row(static_cast<Eigen::Index>(i));
  return out;
}

Matrix gather_rows(const Matrix& values, const std::vector<int32_t>& idx) {
  Matrix out(static_cast<Eigen::Index>(idx.size()), values.cols());
  for (size_t i = 0; i < idx.size(); ++i) out.row(static_cast<Eigen::Index>(i)) = values.row(idx[i]);
  return out;
}

Matrix concat_channels(const Matrix& a, const Matrix& b) {
  Matrix out(a.rows(), a.cols() + b.cols());
  out << a, b;
  return out;
}

Matrix sigmoid(const Matrix& m) { return (1.0F + (-m.array()).exp()).inverse().matrix(); }

}  // namespace

ConvGRU::ConvGRU(int32_t input_channels, int32_t hidden_channels, std::string name)
    : input_channels_(input_channels), hidden_channels_(hidden_channels), name_(std::move(name)),
      conv_z_(input_channels + hidden_channels, hidden_channels, true, name_ + ".update"),
      conv_r_(input_channels + hidden_channels, hidden_channels, true, name_ + ".reset"),
      conv_c_(input_channels + hidden_channels, hidden_channels, true, name_ + ".candidate") {}

Tensor ConvGRU::zero_state(const Tensor& x) const {
  require_sparse(x, input_channels_, name_);
  return make_sparse(ActiveSet::create(x.rows, x.cols, x.sites->batch_size(), {}),
                     Matrix(0, hidden_channels_));
}

Tensor ConvGRU::step(const Tensor& x, const Tensor& h, const RunOptions& run) {
  require_sparse(x, input_channels_, name_ + " (input)");
  require_sparse(h, hidden_channels_, name_ + " (state)");
  const ActiveSetPtr u = union_of(x.sites, h.sites);
  Saved s;
  s.x_sites = x.sites;
  s.h_sites = h.sites;
  s.x_in_union = indices_in(*x.sites, *u);
  s.h_in_union = indices_in(*h.sites, *u);
  const Matrix xu = scatter_rows(x.values, s.x_in_union, u->size());
  s.h_union = scatter_rows(h.values, s.h_in_union, u->size());
  const Tensor xh = make_sparse(u, concat_channels(xu, s.h_union));
  s.z = sigmoid(conv_z_.forward(xh, run).values);
  s.r = sigmoid(conv_r_.forward(xh, run).values);
  const Matrix rh = s.r.cwiseProduct(s.h_union);
  s.c = conv_c_.forward(make_sparse(u, concat_channels(xu, rh)), run).values.array().tanh().matrix();
  Matrix h_new = s.h_union + s.z.cwiseProduct(s.c - s.h_union);  // (1-z).h + z.c
  if (run.record) {
    saved_.push_back(std::move(s));
  }
  return make_sparse(u, std::move(h_new));
}

ConvGRU::Gradients ConvGRU::backward(const Tensor& grad_h_new, const RunOptions& run) {
  if (saved_.empty()) {
    throw std::logic_error(name_ + ": backward without a recorded step");
  }
  Saved s = std::move(saved_.back());
  saved_.pop_back();
  require_sparse(grad_h_new, hidden_channels_, name_ + " (gradient)");
  if (grad_h_new.values.rows() != s.z.rows()) {
    throw std::invalid_argument(name_ + ": gradient has " +
                                std::to_string(grad_h_new.values.rows()) +
                                " sites, the step's output had " + std::to_string(s.z.rows()));
  }
  const ActiveSetPtr u = grad_h_new.sites;
  const Matrix& g = grad_h_new.values;
  const Eigen::Index cx = input_channels_;
  const Eigen::Index ch = hidden_channels_;

  Matrix grad_h = g.cwiseProduct((1.0F - s.z.array()).matrix());
  const Matrix grad_c_pre =
      g.cwiseProduct(s.z).cwiseProduct((1.0F - s.c.array().square()).matrix());
  const Matrix grad_xrh = conv_c_.backward(make_sparse(u, grad_c_pre), run).values;
  Matrix grad_x = grad_xrh.leftCols(cx);
  const Matrix grad_rh = grad_xrh.rightCols(ch);
  grad_h += grad_rh.cwiseProduct(s.r);
  const Matrix grad_r_pre = grad_rh.cwiseProduct(s.h_union)
                                .cwiseProduct(s.r.cwiseProduct((1.0F - s.r.array()).matrix()));
  const Matrix grad_z_pre = g.cwiseProduct(s.c - s.h_union)
                                .cwiseProduct(s.z.cwiseProduct((1.0F - s.z.array()).matrix()));
  // Fixed order (reset gate, then update gate) keeps the sums bit-reproducible.
  const Matrix grad_xh_r = conv_r_.backward(make_sparse(u, grad_r_pre), run).values;
  const Matrix grad_xh_z = conv_z_.backward(make_sparse(u, grad_z_pre), run).values;
  grad_x += grad_xh_r.leftCols(cx) + grad_xh_z.leftCols(cx);
  grad_h += grad_xh_r.rightCols(ch) + grad_xh_z.rightCols(ch);
  return {make_sparse(s.x_sites, gather_rows(grad_x, s.x_in_union)),
          make_sparse(s.h_sites, gather_rows(grad_h, s.h_in_union))};
}

std::vector<Parameter> ConvGRU::parameters() {
  std::vector<Parameter> all;
  for (SubmanifoldConv3x3* conv : {&conv_z_, &conv_r_, &conv_c_}) {
    for (const Parameter& p : conv->parameters()) all.push_back(p);
  }
  return all;
}

void ConvGRU::initialize(Random& rng) {
  for (SubmanifoldConv3x3* conv : {&conv_z_, &conv_r_, &conv_c_}) {
    fill_orthogonal_conv_weight(conv->weight(), conv->in_channels(), rng);
    conv->bias().setZero();
  }
}

void ConvGRU::zero_grad() {
  conv_z_.zero_grad();
  conv_r_.zero_grad();
  conv_c_.zero_grad();
}

void ConvGRU::clear_saved() {
  saved_.clear();
  conv_z_.clear_saved();
  conv_r_.clear_saved();
  conv_c_.clear_saved();
}

void fill_orthogonal_conv_weight(Matrix& weight, int32_t in_channels, Random& rng) {
  const Eigen::Index out = weight.cols();
  const Eigen::Index flat = weight.rows();  // 9 * in_channels
  // QR of the taller orientation gives orthonormal columns; transpose back if needed.
  const bool wide = out < flat;
  const Eigen::Index tall = wide ? flat : out;
  const Eigen::Index narrow = wide ? out : flat;
  Eigen::MatrixXd a(tall, narrow);
  for (Eigen::Index i = 0; i < tall; ++i)
    for (Eigen::Index j = 0; j < narrow; ++j) a(i, j) = rng.normal();
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(a);
  Eigen::MatrixXd q = qr.householderQ() * Eigen::MatrixXd::Identity(tall, narrow);
  const Eigen::MatrixXd r = qr.matrixQR().topRows(narrow).triangularView<Eigen::Upper>();
  for (Eigen::Index j = 0; j < narrow; ++j) {
    if (r(j, j) < 0.0) q.col(j) = -q.col(j);
  }
  const Eigen::MatrixXd rows = wide ? Eigen::MatrixXd(q.transpose()) : q;  // [out x 9*Cin]
  // PyTorch flattening: column index i*9 + k for input channel i and offset k.
  for (Eigen::Index o = 0; o < out; ++o)
    for (int32_t i = 0; i < in_channels; ++i)
      for (int k = 0; k < kKernelOffsets; ++k)
        weight(int64_t{k} * in_channels + i, o) = static_cast<float>(rows(o, int64_t{i} * 9 + k));
}

}  // namespace evrace::nn
