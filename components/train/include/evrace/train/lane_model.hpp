#pragma once
// A trainable window network (any nn::WindowNetwork: SparseVgg, RecurrentDetector, ...) streamed
// in lanes: one window per lane per step, the per-lane state kept here and a lane reset at each
// recording start.

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "evrace/events/histogram.hpp"
#include "evrace/nn/models.hpp"
#include "evrace/train/recording_windows.hpp"

namespace evrace::train {

// "tiny" (channels 4/8/8/16/16, reduce 16, FC 64: fast experiments and the smoke test) or "paper"
// (SPEC.md section 3). Throws std::invalid_argument listing the names otherwise.
nn::ModelConfig model_preset(const std::string& name);

class LaneModel {
 public:
  // architecture: a window network of nn's registry (std::invalid_argument otherwise).
  LaneModel(const std::string& architecture, const nn::ModelConfig& config);
  // Builds the architecture a model file names and loads it (errors name the file).
  static LaneModel load(const std::filesystem::path& path);

  bool recurrent() const { return model_->stateful(); }
  nn::WindowNetwork& model() { return *model_; }
  const nn::ModelConfig& config() const { return model_->config(); }
  nn::YoloGeometry geometry() const { return model_->geometry(); }
  nn::RecurrentState& state() { return state_; }

  // One step: one window per lane (batch index = lane); lanes flagged in `starts` get a zero
  // state first (recurrent only). Returns [lanes x outputs].
  nn::Tensor forward(const nn::Tensor& input, const std::vector<bool>& starts, const nn::RunOptions& run);
  // The same step from the backbone's output of each lane's window (networks with a feature step;
  // a frozen backbone's cached features, feature_cache.hpp): the GRU and the head.
  nn::Tensor forward_features(const nn::Tensor& features, const std::vector<bool>& starts, const nn::RunOptions& run);
  // Backward through the recorded steps (a stateless network: exactly one recorded step per call).
  void backward(const std::vector<nn::Tensor>& grad_outputs, const nn::RunOptions& run);

 private:
  // A state of another lane count is dropped; lanes flagged in `starts` get a zero state.
  void prepare_state(int32_t lanes, const std::vector<bool>& starts);

  std::unique_ptr<nn::WindowNetwork> model_;
  nn::RecurrentState state_;
};

// How many of the head's hidden units (the ReLU after fc1) fire for any lane of `input`, run in
// eval mode; the recurrent model reads a copy of its state (nothing changes). A head whose units
// never fire gives the same boxes for every window: the collapse of docs/MODEL.md.
struct HeadActivity {
  int64_t units = 0;         // hidden units of the head
  int64_t units_firing = 0;  // of them, positive for at least one lane
};
HeadActivity head_activity(LaneModel& model, const nn::Tensor& input);

// The network input of one window per lane, each placed by its own mapping.
nn::Tensor make_batch_input(const std::vector<const std::vector<events::Event>*>& windows,
                            const std::vector<const events::PlaneMapping*>& mappings);

}  // namespace evrace::train
