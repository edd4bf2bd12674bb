#include "evrace/train/lane_model.hpp"

#include <stdexcept>

#include <fmt/core.h>

#include "evrace/nn/architecture_registry.hpp"
#include "evrace/nn/model_file.hpp"
#include "evrace/nn/relu.hpp"

namespace evrace::train {

nn::ModelConfig model_preset(const std::string& name) {
  if (name == "paper") return nn::ModelConfig::paper();
  if (name == "tiny") {
    nn::ModelConfig c;
    c.channels = {4, 8, 8, 16, 16};
    c.reduce_channels = 16;
    c.hidden_features = 64;
    return c;
  }
  throw std::invalid_argument(fmt::format("model config '{}' is not one of: tiny, paper", name));
}

LaneModel::LaneModel(const std::string& architecture, const nn::ModelConfig& config)
    : model_(nn::make_window_network(architecture, config)) {}

LaneModel LaneModel::load(const std::filesystem::path& path) {
  const nn::ModelFileHeader header = nn::read_model_header(path);
  std::unique_ptr<LaneModel> m;
  try {
    m = std::make_unique<LaneModel>(header.architecture, header.config);
  } catch (const std::invalid_argument& e) {
    throw std::runtime_error(fmt::format("{}: {}", path.string(), e.what()));
  }
  nn::load_model(path, m->model());
  return std::move(*m);
}

nn::Tensor LaneModel::forward(const nn::Tensor& input, const std::vector<bool>& starts, const nn::RunOptions& run) {
  if (model_->stateful()) prepare_state(input.batch_size(), starts);
  return model_->forward(input, state_, run);
}

void LaneModel::prepare_state(int32_t lanes, const std::vector<bool>& starts) {
  if (!state_.empty() && state_.h.sites->batch_size() != lanes) state_.reset();
  for (size_t l = 0; l < starts.size(); ++l) {
    if (starts[l]) state_.reset_lane(static_cast<int32_t>(l));
  }
}

nn::Tensor LaneModel::forward_features(const nn::Tensor& features, const std::vector<bool>& starts,
                                       const nn::RunOptions& run) {
  if (!model_->has_feature_step()) {
    throw std::logic_error("forward_features: " + model_->architecture() + " has no separate step from backbone features");
  }
  prepare_state(features.batch_size(), starts);
  return model_->forward_features(features, state_, run);
}

void LaneModel::backward(const std::vector<nn::Tensor>& grad_outputs, const nn::RunOptions& run) {
  model_->backward(grad_outputs, run);
}

HeadActivity head_activity(LaneModel& model, const nn::Tensor& input) {
  const nn::RunOptions run;  // eval mode, nothing recorded
  nn::Tensor x = model.model().head_input(input, model.state(), run);
  // Run the head up to its hidden ReLU (sparse-to-dense, fc1, ReLU) and count there.
  for (const auto& layer : model.model().head().layers()) {
    x = layer->forward(x, run);
    if (dynamic_cast<const nn::ReLU*>(layer.get()) != nullptr) break;
  }
  HeadActivity a;
  a.units = x.values.cols();
  for (Eigen::Index k = 0; k < x.values.cols(); ++k) {
    if ((x.values.col(k).array() > 0.0F).any()) ++a.units_firing;
  }
  return a;
}

nn::Tensor make_batch_input(const std::vector<const std::vector<events::Event>*>& windows,
                            const std::vector<const events::PlaneMapping*>& mappings) {
  if (windows.empty() || windows.size() != mappings.size()) {
    throw std::invalid_argument("make_batch_input: need one mapping per window");
  }
  events::SparseInput in;
  in.rows = mappings[0]->plane_rows();
  in.cols = mappings[0]->plane_cols();
  for (size_t i = 0; i < windows.size(); ++i) events::append_sparse_window(in, *windows[i], *mappings[i]);
  return nn::make_input_from<events::SparseSite>(static_cast<int32_t>(in.rows), static_cast<int32_t>(in.cols),
                                                 in.batch_size, in.sites, in.features);
}

}  // namespace evrace::train
