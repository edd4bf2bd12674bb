// Adam with bias correction and a binary state file.

#include "evrace/nn/adam.hpp"

#include <bit>
#include <cmath>
#include <istream>
#include <iterator>
#include <ostream>
#include <stdexcept>
#include <string>

#include "evrace/nn/binary_io.hpp"

static_assert(std::endian::native == std::endian::little, "binary files assume a little-endian host");

namespace evrace::nn {

namespace {
constexpr char kMagic[8] = {'E', 'V', 'A', 'D', 'A', 'M', '0', '1'};
constexpr uint32_t kVersion = 1;
}  // namespace

Adam::Adam(std::vector<Parameter> parameters, AdamOptions options)
    : parameters_(std::move(parameters)), options_(options) {
  for (const Parameter& p : parameters_) {
    if (p.value == nullptr || p.grad == nullptr || p.value->rows() != p.grad->rows() ||
        p.value->cols() != p.grad->cols()) {
      throw std::invalid_argument("adam: parameter " + p.name + " has no gradient of its shape");
    }
    m_.push_back(Eigen::MatrixXd::Zero(p.value->rows(), p.value->cols()));
    v_.push_back(Eigen::MatrixXd::Zero(p.value->rows(), p.value->cols()));
  }
  scales_.assign(parameters_.size(), 1.0);
}

void Adam::set_learning_rate_scales(std::vector<double> scales) {
  if (scales.size() != parameters_.size()) {
    throw std::invalid_argument("adam: " + std::to_string(scales.size()) + " learning-rate scales for " +
                                std::to_string(parameters_.size()) + " parameters");
  }
  for (size_t k = 0; k < scales.size(); ++k) {
    if (!(scales[k] > 0.0) || !std::isfinite(scales[k])) {
      throw std::invalid_argument("adam: learning-rate scale of " + parameters_[k].name + " is " +
                                  std::to_string(scales[k]) + " (must be finite and > 0)");
    }
  }
  scales_ = std::move(scales);
}

int Adam::parameter_index(const std::string& name) const {
  for (size_t k = 0; k < parameters_.size(); ++k) {
    if (parameters_[k].name == name) return static_cast<int>(k);
  }
  return -1;
}

void Adam::reset_moments(int parameter, Eigen::Index row, Eigen::Index col, Eigen::Index rows, Eigen::Index cols) {
  if (parameter < 0 || static_cast<size_t>(parameter) >= parameters_.size()) {
    throw std::out_of_range("adam: no parameter " + std::to_string(parameter));
  }
  Eigen::MatrixXd& m = m_[static_cast<size_t>(parameter)];
  if (row < 0 || col < 0 || rows < 0 || cols < 0 || row + rows > m.rows() || col + cols > m.cols()) {
    throw std::out_of_range("adam: block outside " + parameters_[static_cast<size_t>(parameter)].name);
  }
  m.block(row, col, rows, cols).setZero();
  v_[static_cast<size_t>(parameter)].block(row, col, rows, cols).setZero();
}

void Adam::step() {
  ++steps_;
  const double t = static_cast<double>(steps_);
  const double c1 = 1.0 - std::pow(options_.beta1, t);
  const double c2 = 1.0 - std::pow(options_.beta2, t);
  for (size_t k = 0; k < parameters_.size(); ++k) {
    Matrix& value = *parameters_[k].value;
    const Matrix& grad = *parameters_[k].grad;
    Eigen::MatrixXd& m = m_[k];
    Eigen::MatrixXd& v = v_[k];
    const double lr = options_.learning_rate * scales_[k];  // exactly the rate when the scale is 1
    for (Eigen::Index r = 0; r < value.rows(); ++r)
      for (Eigen::Index c = 0; c < value.cols(); ++c) {
        const double g = grad(r, c);
        m(r, c) = options_.beta1 * m(r, c) + (1.0 - options_.beta1) * g;
        v(r, c) = options_.beta2 * v(r, c) + (1.0 - options_.beta2) * g * g;
        const double update = lr * (m(r, c) / c1) / (std::sqrt(v(r, c) / c2) + options_.epsilon);
        value(r, c) = static_cast<float>(value(r, c) - update);
      }
  }
}

void Adam::zero_grad() {
  for (Parameter& p : parameters_) p.grad->setZero();
}

void Adam::save(std::ostream& out) const {
  std::vector<uint8_t> buf;
  size_t values = 0;
  for (const Eigen::MatrixXd& m : m_) values += 2 * static_cast<size_t>(m.size());
  buf.reserve(64 + values * sizeof(double) + parameters_.size() * 96);  // one allocation
  binio::put_bytes(buf, kMagic, sizeof kMagic);
  binio::put<uint32_t>(buf, kVersion);
  binio::put<int64_t>(buf, steps_);
  binio::put<uint32_t>(buf, static_cast<uint32_t>(parameters_.size()));
  for (size_t k = 0; k < parameters_.size(); ++k) {
    binio::put_string(buf, parameters_[k].name);
    binio::put<int64_t>(buf, m_[k].rows());
    binio::put<int64_t>(buf, m_[k].cols());
    // Row-major order, like the parameters (one block copy per moment: the same bytes as
    // putting each double in turn, binio's native little-endian layout).
    for (const Eigen::MatrixXd* s : {&m_[k], &v_[k]}) {
      const Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rows = *s;
      binio::put_bytes(buf, rows.data(), static_cast<size_t>(rows.size()) * sizeof(double));
    }
  }
  out.write(reinterpret_cast<const char*>(buf.data()), static_cast<std::streamsize>(buf.size()));
  if (!out) throw std::runtime_error("adam: writing the optimiser state failed");
}

void Adam::load(std::istream& in, const std::string& source) {
  const std::vector<uint8_t> buf((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  binio::Reader rd(buf.data(), buf.size(), source);
  char magic[8];
  rd.bytes(magic, sizeof magic, "magic");
  if (!std::equal(magic, magic + 8, kMagic)) throw std::runtime_error(source + ": not an Adam state file (bad magic)");
  const auto version = rd.get<uint32_t>("version");
  if (version != kVersion) {
    throw std::runtime_error(source + ": Adam state version " + std::to_string(version) + ", this build reads " +
                             std::to_string(kVersion));
  }
  const auto steps = rd.get<int64_t>("step count");
  const auto count = rd.get<uint32_t>("parameter count");
  if (count != parameters_.size()) {
    throw std::runtime_error(source + ": state for " + std::to_string(count) + " parameters, the optimiser has " +
                             std::to_string(parameters_.size()));
  }
  std::vector<Eigen::MatrixXd> m(count), v(count);
  for (size_t k = 0; k < count; ++k) {
    const std::string name = rd.string("parameter name");
    const auto rows = rd.get<int64_t>("rows");
    const auto cols = rd.get<int64_t>("cols");
    const Parameter& p = parameters_[k];
    if (name != p.name) throw std::runtime_error(source + ": parameter " + std::to_string(k) + " is '" + name + "', expected '" + p.name + "'");
    if (rows != p.value->rows() || cols != p.value->cols()) {
      throw std::runtime_error(source + ": parameter '" + name + "' is " + std::to_string(rows) + " x " +
                               std::to_string(cols) + " in the state, " + std::to_string(p.value->rows()) + " x " +
                               std::to_string(p.value->cols()) + " in the model");
    }
    for (Eigen::MatrixXd* s : {&m[k], &v[k]}) {
      s->resize(rows, cols);
      for (Eigen::Index r = 0; r < rows; ++r)
        for (Eigen::Index c = 0; c < cols; ++c) (*s)(r, c) = rd.get<double>("moment value");
    }
  }
  if (rd.remaining() != 0) {
    throw std::runtime_error(source + ": " + std::to_string(rd.remaining()) + " unexpected bytes after the state");
  }
  steps_ = steps;
  m_ = std::move(m);
  v_ = std::move(v);
}

}  // namespace evrace::nn
