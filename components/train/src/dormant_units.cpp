#include "evrace/train/dormant_units.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include <fmt/core.h>

#include "evrace/nn/random.hpp"
#include "evrace/nn/relu.hpp"

namespace evrace::train {

namespace {

nn::Sequential& head_of(LaneModel& model) { return model.model().head(); }

nn::Parameter find_parameter(nn::Sequential& head, const std::string& name) {
  for (const nn::Parameter& p : head.parameters()) {
    if (p.name == name) return p;
  }
  throw std::invalid_argument("dormant units: the head has no parameter " + name);
}

}  // namespace

DormantUnitRecycler::DormantUnitRecycler(LaneModel& model) {
  nn::Sequential& head = head_of(model);
  for (const auto& layer : head.layers()) {
    if (const auto* relu = dynamic_cast<const nn::ReLU*>(layer.get())) {
      relu_ = relu;
      break;
    }
  }
  if (relu_ == nullptr) throw std::invalid_argument("dormant units: the head has no ReLU");
  fc1_weight_ = find_parameter(head, "head.fc1.weight");
  fc1_bias_ = find_parameter(head, "head.fc1.bias");
  fc2_weight_ = find_parameter(head, "head.fc2.weight");
  const Eigen::Index units = fc1_weight_.value->cols();
  if (fc1_bias_.value->cols() != units || fc2_weight_.value->rows() != units) {
    throw std::invalid_argument(fmt::format("dormant units: head.fc1 has {} units but head.fc2 takes {}", units,
                                            fc2_weight_.value->rows()));
  }
  fired_.assign(static_cast<size_t>(units), 0);
}

void DormantUnitRecycler::observe_last_step() {
  const nn::Tensor* out = relu_->last_saved();
  if (out == nullptr) throw std::logic_error("dormant units: the head's ReLU recorded no forward");
  const nn::Matrix& y = out->values;
  if (y.cols() != units()) throw std::logic_error("dormant units: the ReLU's output has another width");
  for (Eigen::Index k = 0; k < y.cols(); ++k) {
    fired_[static_cast<size_t>(k)] += (y.col(k).array() > 0.0F).count();
  }
  windows_ += y.rows();
}

int64_t DormantUnitRecycler::recycle(nn::Adam& adam, uint64_t seed) {
  const int w1 = adam.parameter_index(fc1_weight_.name);
  const int b1 = adam.parameter_index(fc1_bias_.name);
  const int w2 = adam.parameter_index(fc2_weight_.name);
  int64_t recycled = 0;
  if (w1 >= 0 && b1 >= 0 && w2 >= 0 && windows_ > 0) {
    nn::Matrix& in = *fc1_weight_.value;
    const double stddev = std::sqrt(2.0 / static_cast<double>(in.rows()));
    nn::Random rng(seed);
    nn::Matrix column(in.rows(), 1);
    for (Eigen::Index k = 0; k < in.cols(); ++k) {
      if (fired_[static_cast<size_t>(k)] > 0) continue;
      nn::fill_normal(column, rng, stddev);
      in.col(k) = column;
      (*fc1_bias_.value)(0, k) = 0.0F;
      fc2_weight_.value->row(k).setZero();
      adam.reset_moments(w1, 0, k, in.rows(), 1);
      adam.reset_moments(b1, 0, k, 1, 1);
      adam.reset_moments(w2, k, 0, 1, fc2_weight_.value->cols());
      ++recycled;
    }
  }
  fired_.assign(fired_.size(), 0);
  windows_ = 0;
  return recycled;
}

void DormantUnitRecycler::restore(const std::vector<int64_t>& fired, int64_t windows) {
  if (fired.size() != fired_.size() || windows < 0) {
    throw std::invalid_argument(fmt::format("dormant units: {} counts for {} units", fired.size(), fired_.size()));
  }
  for (int64_t f : fired) {
    if (f < 0 || f > windows) throw std::invalid_argument(fmt::format("dormant units: count {} of {} windows", f, windows));
  }
  fired_ = fired;
  windows_ = windows;
}

}  // namespace evrace::train
