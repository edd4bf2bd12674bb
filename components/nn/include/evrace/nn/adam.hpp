#pragma once
// Adam (Kingma & Ba) with bias correction, SPEC.md section 5 defaults (lr 1e-4):
//   m = b1 m + (1-b1) g;  v = b2 v + (1-b2) g^2;
//   p -= lr * (m / (1 - b1^t)) / (sqrt(v / (1 - b2^t)) + eps)
// (torch.optim.Adam's update, no weight decay). Moments are kept in double per parameter so the
// update does not depend on float rounding of the moment accumulation. The state (step count and
// moments, with parameter names and shapes) can be saved and loaded to resume training exactly.

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "evrace/nn/layer.hpp"

namespace evrace::nn {

struct AdamOptions {
  double learning_rate = 1e-4;
  double beta1 = 0.9;
  double beta2 = 0.999;
  double epsilon = 1e-8;
};

class Adam {
 public:
  // The parameters' value and grad pointers must outlive the optimiser.
  explicit Adam(std::vector<Parameter> parameters, AdamOptions options = {});

  // One update from the current gradients (gradients are left as they are).
  void step();
  void zero_grad();
  int64_t steps() const { return steps_; }
  const AdamOptions& options() const { return options_; }
  void set_learning_rate(double lr) { options_.learning_rate = lr; }
  // Per-parameter multipliers of the learning rate, in the order of the constructor's parameters
  // (default: all 1). Not part of the saved state: a resumed run passes them again.
  void set_learning_rate_scales(std::vector<double> scales);
  const std::vector<double>& learning_rate_scales() const { return scales_; }
  // Index of the parameter named `name` in the constructor's order; -1 if it is not optimised here.
  int parameter_index(const std::string& name) const;
  // Zeroes both moments of a block of one parameter (rows x cols from (row, col)): a weight that is
  // re-initialised starts its statistics afresh. Throws std::out_of_range for a bad block.
  void reset_moments(int parameter, Eigen::Index row, Eigen::Index col, Eigen::Index rows, Eigen::Index cols);

  // Binary state: magic "EVADAM01", u32 version 1, i64 steps, u32 count, then per parameter
  // name (u32 length + bytes), i64 rows, i64 cols, rows*cols doubles m, then v; little-endian.
  void save(std::ostream& out) const;
  // Throws std::runtime_error naming `source` and the mismatching parameter (name, shape, count)
  // or "truncated"; the optimiser is unchanged on error.
  void load(std::istream& in, const std::string& source);

 private:
  std::vector<Parameter> parameters_;
  AdamOptions options_;
  int64_t steps_ = 0;
  std::vector<Eigen::MatrixXd> m_, v_;
  std::vector<double> scales_;
};

}  // namespace evrace::nn
