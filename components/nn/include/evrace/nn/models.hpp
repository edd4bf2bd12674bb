#pragma once
// The three networks of SPEC.md section 3:
//  - RecurrentDetector: sparse VGG backbone, 3x3/2 reduce conv, ConvGRU, FC head (14,880,353
//    parameters at the paper's sizes);
//  - SparseVgg: the same without the GRU (11,340,641);
//  - DenseVgg: dense 3x3 "same" convs 16/32/64/128/256 with the same BN+ReLU and pools, dense conv
//    256->512 stride 2, FC 17920->1024->385 (21,106,017).
// Plane arithmetic at 191 x 255: blocks 1-4 end in a 3x3/2 pool, 191x255 -> 95x127 -> 47x63 ->
// 23x31 -> 11x15, block 5 keeps 11x15, the reduce conv gives 5x7 (the YOLO grid, 11 channels per
// cell). Every conv except the GRU's has no bias (a batch norm follows). All sizes are in
// ModelConfig so tests can build the same structure with tiny channel counts.
//
// Parameter and buffer names are stable ("block1.conv1.weight", "head.fc1.bias", ...), shared by
// SparseVgg and RecurrentDetector for the backbone and head (stage-3 carry-over, model files).

#include <array>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "evrace/nn/conv_gru.hpp"
#include "evrace/nn/layer.hpp"
#include "evrace/nn/yolo.hpp"

namespace evrace::nn {

struct ModelConfig {
  int32_t rows = 191;
  int32_t cols = 255;
  int32_t input_channels = 2;                          // [off, on] counts
  std::array<int32_t, 5> channels{16, 32, 64, 128, 256};  // blocks 1-5
  int32_t reduce_channels = 256;                       // sparse models; DenseVgg uses 512
  int32_t hidden_features = 1024;
  int32_t boxes_per_cell = 2;
  int32_t classes = 1;

  int32_t cell_channels() const { return 5 * boxes_per_cell + classes; }  // 11
  // The output grid after four pools and the reduce conv (5 x 7 at 191 x 255); throws
  // std::invalid_argument if the plane is too small for it.
  int32_t grid_rows() const;
  int32_t grid_cols() const;
  int32_t outputs() const { return grid_rows() * grid_cols() * cell_channels(); }  // 385
  // The YOLO decoding geometry of this plane and grid.
  YoloGeometry yolo_geometry() const { return {rows, cols, grid_rows(), grid_cols()}; }

  static ModelConfig paper() { return {}; }
  static ModelConfig dense_paper() {
    ModelConfig c;
    c.reduce_channels = 512;
    return c;
  }
};

// A model input from plain arrays (nn does not depend on the events library): sites sorted by
// (batch, row, col), features [n_sites x channels] row-major (events: [off, on] per site).
// Throws std::invalid_argument on a feature count that is not a multiple of the site count, or a
// bad site (ActiveSet::create's message).
Tensor make_input(int32_t rows, int32_t cols, int32_t batch, std::span<const Site> sites,
                  std::span<const float> features);
// Same, for any site type with batch/row/col members (e.g. events::SparseSite).
template <class SiteLike>
Tensor make_input_from(int32_t rows, int32_t cols, int32_t batch, std::span<const SiteLike> sites,
                       std::span<const float> features) {
  std::vector<Site> copy;
  copy.reserve(sites.size());
  for (const SiteLike& s : sites) copy.push_back({s.batch, s.row, s.col});
  return make_input(rows, cols, batch, copy, features);
}

// A layer sequence run forward in order and backward in reverse (the Layer stack rule).
class Sequential {
 public:
  void add(std::unique_ptr<Layer> layer) { layers_.push_back(std::move(layer)); }
  Tensor forward(Tensor x, const RunOptions& run);
  Tensor backward(Tensor grad, const RunOptions& run);
  std::vector<Parameter> parameters();
  std::vector<Buffer> buffers();
  void initialize(Random& rng);
  void clear_saved();
  const std::vector<std::unique_ptr<Layer>>& layers() const { return layers_; }

 private:
  std::vector<std::unique_ptr<Layer>> layers_;
};

// Switches every Linear layer of `layers` whose weights are exactly halves to its half copy for
// inference (Linear::use_half_weights); returns how many did. For a model loaded from an fp16
// file this changes only the summation order of the products, not their terms.
int use_half_weights(Sequential& layers);

// Common model surface (used by the optimiser and model files).
class Model {
 public:
  virtual ~Model() = default;
  virtual std::string architecture() const = 0;  // "recurrent_detector", "sparse_vgg", "dense_vgg"
  virtual const ModelConfig& config() const = 0;
  virtual std::vector<Parameter> parameters() = 0;
  virtual std::vector<Buffer> buffers() = 0;
  // Deterministic initialisation (SPEC.md sections 2-3) from one seed.
  virtual void initialize(uint64_t seed) = 0;
  virtual void clear_saved() = 0;
  void zero_grad();
  int64_t parameter_count();
};

// The hidden state of every lane (sample index of the batch): one sparse tensor on the grid,
// 256 channels; a lane with no active site is the zero state. Lanes are independent.
struct RecurrentState {
  Tensor h;  // empty (no active set) = all lanes zero
  bool empty() const { return h.sites == nullptr; }
  // Zeroes one lane (drops its sites); throws std::out_of_range for a lane outside the batch.
  void reset_lane(int32_t lane);
  void reset() { h = Tensor{}; }
};

// A network that detects gates window by window, the interface every detector, trainer and tool
// uses (no one casts to a concrete network): one sparse window per lane in (batch index = lane),
// the YOLO outputs per lane out ([lanes x grid cells * 11]), with a state per lane carried from
// window to window (a feed-forward network leaves it empty). A new architecture is one class
// implementing this plus one line in architectures.cpp (architecture_registry.hpp).
class WindowNetwork : public Model {
 public:
  // One window per lane; updates `state` (an empty state is the zero state). With run.record the
  // step is saved for backward().
  virtual Tensor forward(const Tensor& input, RecurrentState& state, const RunOptions& run) = 0;
  // Back-propagates every recorded step, most recent first (grad_outputs[t] for step t in forward
  // order); returns the input gradients in forward order. A stateless network takes one step.
  virtual std::vector<Tensor> backward(const std::vector<Tensor>& grad_outputs, const RunOptions& run) = 0;
  // The input of the head for this window (eval mode, nothing recorded, `state` not changed):
  // for diagnostics of the head's hidden units.
  virtual Tensor head_input(const Tensor& input, const RecurrentState& state, const RunOptions& run) = 0;
  // True when the outputs depend on earlier windows (the state is used).
  virtual bool stateful() const = 0;
  virtual Sequential& backbone() = 0;
  virtual Sequential& head() = 0;
  // Optional: the step from the backbone's output (a frozen backbone's cached features), for
  // networks whose backbone is a separate stage before a stateful part. Default: not supported.
  virtual bool has_feature_step() const { return false; }
  virtual Tensor forward_features(const Tensor& features, RecurrentState& state, const RunOptions& run);
  YoloGeometry geometry() const { return config().yolo_geometry(); }
};

// Input [batch x in] sparse on the rows x cols plane -> dense [batch x outputs].
class SparseVgg : public WindowNetwork {
 public:
  explicit SparseVgg(ModelConfig config = ModelConfig::paper());
  std::string architecture() const override { return "sparse_vgg"; }
  const ModelConfig& config() const override { return config_; }
  Tensor forward(const Tensor& input, const RunOptions& run);
  // Gradient of the most recent recorded forward; returns the input gradient.
  Tensor backward(const Tensor& grad_output, const RunOptions& run);
  // WindowNetwork: the state is ignored (left as it is); backward takes exactly one step.
  Tensor forward(const Tensor& input, RecurrentState& state, const RunOptions& run) override;
  std::vector<Tensor> backward(const std::vector<Tensor>& grad_outputs, const RunOptions& run) override;
  Tensor head_input(const Tensor& input, const RecurrentState& state, const RunOptions& run) override;
  bool stateful() const override { return false; }
  std::vector<Parameter> parameters() override;
  std::vector<Buffer> buffers() override;
  void initialize(uint64_t seed) override;
  void clear_saved() override;

  Sequential& backbone() override { return backbone_; }
  Sequential& head() override { return head_; }

 private:
  ModelConfig config_;
  Sequential backbone_;  // blocks 1-5 + reduce conv + BNReLU
  Sequential head_;      // sparse-to-dense, fc1, ReLU, fc2
};

class RecurrentDetector : public WindowNetwork {
 public:
  explicit RecurrentDetector(ModelConfig config = ModelConfig::paper());
  std::string architecture() const override { return "recurrent_detector"; }
  const ModelConfig& config() const override { return config_; }
  // One window per lane; updates state.h to h' (same batch as the input; an empty state is
  // zero). With run.record the step is saved for backward (truncated BPTT over the recorded steps).
  Tensor forward(const Tensor& input, RecurrentState& state, const RunOptions& run) override;
  // The same step from the backbone's output (what backbone().forward(input) gives: sparse,
  // reduce_channels on the grid plane): the GRU and the head only. Training with a frozen
  // backbone runs its backbone once per window and keeps the result (train::FeatureCache).
  bool has_feature_step() const override { return true; }
  Tensor forward_features(const Tensor& features, RecurrentState& state, const RunOptions& run) override;
  Tensor head_input(const Tensor& input, const RecurrentState& state, const RunOptions& run) override;
  bool stateful() const override { return true; }
  // Back-propagates every recorded step, most recent first: grad_outputs[t] is the gradient of
  // the loss with respect to step t's output (in forward order). The gradient into the state
  // before the first recorded step is dropped (truncation). Returns the input gradients in
  // forward order. Steps recorded by forward_features() stop at the features: their "input
  // gradient" is the gradient of the features, and the backbone is not touched.
  std::vector<Tensor> backward(const std::vector<Tensor>& grad_outputs, const RunOptions& run) override;
  size_t recorded_steps() const { return steps_.size(); }
  std::vector<Parameter> parameters() override;
  std::vector<Buffer> buffers() override;
  void initialize(uint64_t seed) override;
  void clear_saved() override;

  Sequential& backbone() override { return backbone_; }
  ConvGRU& gru() { return gru_; }
  Sequential& head() override { return head_; }

 private:
  struct Step {
    ActiveSetPtr h_in;   // the state the step read (after any lane reset)
    ActiveSetPtr h_out;  // the state it produced
    bool through_backbone = true;  // false: recorded by forward_features()
  };
  Tensor gru_and_head(const Tensor& x, RecurrentState& state, const RunOptions& run, bool through_backbone);
  ModelConfig config_;
  Sequential backbone_;
  ConvGRU gru_;
  Sequential head_;
  std::vector<Step> steps_;
};

// Dense input [batch x in*rows*cols] channel-major (SparseToDense of the sparse input) ->
// dense [batch x outputs].
class DenseVgg : public Model {
 public:
  explicit DenseVgg(ModelConfig config = ModelConfig::dense_paper());
  std::string architecture() const override { return "dense_vgg"; }
  const ModelConfig& config() const override { return config_; }
  Tensor forward(const Tensor& input, const RunOptions& run);
  Tensor backward(const Tensor& grad_output, const RunOptions& run);
  std::vector<Parameter> parameters() override;
  std::vector<Buffer> buffers() override;
  void initialize(uint64_t seed) override;
  void clear_saved() override;

  Sequential& layers() { return layers_; }

 private:
  ModelConfig config_;
  Sequential layers_;
};

// Stage 3 (SPEC.md section 5): copies every parameter and batch-norm buffer of `from` into the
// tensor of the same name in `to` (a trained SparseVgg into a RecurrentDetector: backbone and
// head; the GRU keeps its own initialisation). Throws std::invalid_argument naming the tensor if
// `to` lacks it or its shape differs.
void carry_over_weights(Model& from, Model& to);

}  // namespace evrace::nn
