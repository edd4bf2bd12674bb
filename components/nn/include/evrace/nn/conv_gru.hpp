#pragma once
// The convolutional GRU of SPEC.md section 3, on sparse tensors:
//   z = sigmoid(Wz * [x, h]); r = sigmoid(Wr * [x, h]); c = tanh(Wc * [x, r . h]);
//   h' = (1 - z) . h + z . c
// [a, b] = channel concat (x first), * = submanifold 3x3 conv with bias, . = elementwise.
// The convolutions run on the union of the active sets of x and h; h' lives on that union (so
// the state's active set can only grow along a sequence). A sequence starts from zero_state().
//
// It takes two inputs, so it is not a Layer; it follows the same conventions: step() records for
// backward when run.record is set, backward() consumes the most recent step (LIFO, so BPTT over
// k steps is k backward() calls in reverse order) and parameter gradients accumulate.

#include <vector>

#include "evrace/nn/layer.hpp"
#include "evrace/nn/submanifold_conv3x3.hpp"

namespace evrace::nn {

class ConvGRU {
 public:
  ConvGRU(int32_t input_channels, int32_t hidden_channels, std::string name = "gru");

  // An all-zero state with no active site over x's plane and batch.
  Tensor zero_state(const Tensor& x) const;
  // x: [sites x input_channels], h: [sites x hidden_channels] over the same plane and batch.
  Tensor step(const Tensor& x, const Tensor& h, const RunOptions& run);

  struct Gradients {
    Tensor x;  // on x's active set
    Tensor h;  // on h's active set
  };
  Gradients backward(const Tensor& grad_h_new, const RunOptions& run);

  std::vector<Parameter> parameters();
  // Orthogonal gate weights (rows of the [Ch x 9*Cin] PyTorch-order flattening orthonormal),
  // biases 0 (SPEC.md section 3).
  void initialize(Random& rng);
  void zero_grad();
  void clear_saved();
  size_t saved_count() const { return saved_.size(); }

  SubmanifoldConv3x3& update_gate() { return conv_z_; }
  SubmanifoldConv3x3& reset_gate() { return conv_r_; }
  SubmanifoldConv3x3& candidate() { return conv_c_; }

 private:
  struct Saved {
    ActiveSetPtr x_sites, h_sites;
    std::vector<int32_t> x_in_union, h_in_union;  // site index in the union, per site
    Matrix h_union, z, r, c;                       // on the union
  };

  int32_t input_channels_;
  int32_t hidden_channels_;
  std::string name_;
  SubmanifoldConv3x3 conv_z_;
  SubmanifoldConv3x3 conv_r_;
  SubmanifoldConv3x3 conv_c_;
  std::vector<Saved> saved_;
};

// Fills a [9*Cin x Cout] conv weight so that its [Cout x Cin*9] flattening (PyTorch's
// [out][in][kh][kw] order) has orthonormal rows (or columns, if Cout > 9*Cin), like
// torch.nn.init.orthogonal_: QR of a normal matrix with the signs of R's diagonal folded in.
void fill_orthogonal_conv_weight(Matrix& weight, int32_t in_channels, Random& rng);

}  // namespace evrace::nn
