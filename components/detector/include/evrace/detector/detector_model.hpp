#pragma once
// The network the detector runs: any nn::WindowNetwork (the paper's RecurrentDetector, whose GRU
// state is carried from window to window, or a SparseVgg without state), with the ModelConfig a
// model file carries, plus the thread pool it runs on. One window (batch 1) per forward().

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "evrace/detector/model_contract.hpp"
#include "evrace/nn/models.hpp"
#include "evrace/nn/thread_pool.hpp"
#include "evrace/nn/yolo.hpp"

namespace evrace::detector {

class DetectorModel {
 public:
  // Takes a built (and loaded or initialised) network; threads >= 1. Throws
  // std::invalid_argument for a model that does not take [off, on] counts (input_channels != 2)
  // or does not decode 2 boxes and 1 class per cell. The head's fully connected layers run from
  // half copies of their weights where those are exactly halves (an fp16 model file): the same
  // terms, half the memory traffic of the batch-1 products (nn/half_weights.hpp); half_weights
  // false keeps them fp32 (evrace eval --float-weights).
  DetectorModel(std::unique_ptr<nn::WindowNetwork> model, int threads, std::string source,
                bool half_weights = true);
  // Runs a network owned elsewhere (the trainer's validation scores the model it trains); the
  // network must outlive this object. Its weights are used as they are (half copies only where
  // the owner made them).
  DetectorModel(nn::WindowNetwork& borrowed, int threads, std::string source);

  // One window's sparse input (batch 1) -> the YOLO outputs of that window (grid*11 values).
  // The recurrent model updates its state.
  std::vector<float> forward(const nn::Tensor& input);
  void reset_state();  // zero state (a stateless network has none)
  const nn::RecurrentState& state() const { return state_; }  // for diagnostics and benchmarks
  // Per-layer timings of every later forward go to `profile` (null: none); bench detector.
  void set_profile(nn::LayerProfile* profile) { profile_ = profile; }
  bool recurrent() const { return model_->stateful(); }
  bool state_is_zero() const { return !model_->stateful() || state_.empty(); }

  const nn::ModelConfig& config() const { return model_->config(); }
  nn::YoloGeometry geometry() const { return model_->geometry(); }
  std::string architecture() const { return model_->architecture(); }
  const std::string& source() const { return source_; }  // file name or "random-init seed N"
  // What the model file says its caller must do (defaults for a model without metadata).
  const ModelContract& contract() const { return contract_; }
  void set_contract(const ModelContract& contract) { contract_ = contract; }
  // The network itself, for training-side code and tests. Taking its parameters() drops the half
  // weight copies (they are how weights change): use parameter_count() for a count.
  nn::WindowNetwork& model() { return *model_; }
  int64_t parameter_count() const { return parameter_count_; }
  int threads() const { return pool_ ? pool_->threads() : 1; }
  // Head layers now running from half weight copies (0 for fp32 weights or a CPU without F16C).
  int half_weight_layers() const;

 private:
  void check_and_start(int threads);

  std::unique_ptr<nn::WindowNetwork> owned_;
  nn::WindowNetwork* model_ = nullptr;
  nn::RecurrentState state_;
  std::unique_ptr<nn::ThreadPool> pool_;
  nn::LayerProfile* profile_ = nullptr;  // null for one thread (the calling thread)
  std::string source_;
  ModelContract contract_;
  int64_t parameter_count_ = 0;
};

// Reads the header, builds the architecture it names with the file's ModelConfig and loads the
// weights. Throws std::runtime_error naming the file (nn's load_model messages, or an
// architecture the detector does not run).
std::unique_ptr<DetectorModel> load_detector_model(const std::filesystem::path& path, int threads,
                                                   bool half_weights = true);

// A randomly initialised network (development and demos only: its detections mean nothing).
std::unique_ptr<DetectorModel> random_detector_model(
    uint64_t seed, int threads, const nn::ModelConfig& config = nn::ModelConfig::paper(),
    const std::string& architecture = "recurrent_detector");

}  // namespace evrace::detector
