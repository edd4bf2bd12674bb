#include "evrace/train/detector_model.hpp"

#include <stdexcept>

#include <fmt/core.h>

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

DetectorModel::DetectorModel(const std::string& architecture, const nn::ModelConfig& config) {
  if (architecture != "sparse_vgg" && architecture != "recurrent_detector") {
    throw std::invalid_argument(
        fmt::format("architecture '{}' cannot be trained or evaluated here (sparse_vgg, recurrent_detector)", architecture));
  }
  model_ = nn::make_model(architecture, config);
  vgg_ = dynamic_cast<nn::SparseVgg*>(model_.get());
  rnn_ = dynamic_cast<nn::RecurrentDetector*>(model_.get());
}

DetectorModel DetectorModel::load(const std::filesystem::path& path) {
  const nn::ModelFileHeader header = nn::read_model_header(path);
  if (header.architecture != "sparse_vgg" && header.architecture != "recurrent_detector") {
    throw std::runtime_error(fmt::format("{}: architecture '{}' is not supported (sparse_vgg, recurrent_detector)",
                                         path.string(), header.architecture));
  }
  DetectorModel m(header.architecture, header.config);
  nn::load_model(path, m.model());
  return m;
}

nn::YoloGeometry DetectorModel::geometry() const {
  return config().yolo_geometry();
}

nn::Tensor DetectorModel::forward(const nn::Tensor& input, const std::vector<bool>& starts, const nn::RunOptions& run) {
  if (vgg_) return vgg_->forward(input, run);
  prepare_state(input.batch_size(), starts);
  return rnn_->forward(input, state_, run);
}

void DetectorModel::prepare_state(int32_t lanes, const std::vector<bool>& starts) {
  if (!state_.empty() && state_.h.sites->batch_size() != lanes) state_.reset();
  for (size_t l = 0; l < starts.size(); ++l) {
    if (starts[l]) state_.reset_lane(static_cast<int32_t>(l));
  }
}

nn::Tensor DetectorModel::forward_features(const nn::Tensor& features, const std::vector<bool>& starts,
                                           const nn::RunOptions& run) {
  if (!rnn_) throw std::logic_error("forward_features: only the recurrent detector has a separate backbone step");
  prepare_state(features.batch_size(), starts);
  return rnn_->forward_features(features, state_, run);
}

void DetectorModel::backward(const std::vector<nn::Tensor>& grad_outputs, const nn::RunOptions& run) {
  if (vgg_) {
    if (grad_outputs.size() != 1) throw std::logic_error("sparse_vgg backward: one step at a time");
    vgg_->backward(grad_outputs[0], run);
    return;
  }
  rnn_->backward(grad_outputs, run);
}

HeadActivity head_activity(DetectorModel& model, const nn::Tensor& input) {
  const nn::RunOptions run;  // eval mode, nothing recorded
  nn::Tensor x;
  nn::Sequential* head = nullptr;
  if (model.vgg()) {
    x = model.vgg()->backbone().forward(input, run);
    head = &model.vgg()->head();
  } else {
    nn::RecurrentState state = model.state();
    model.rnn()->forward(input, state, run);
    x = state.h;
    head = &model.rnn()->head();
  }
  // Run the head up to its hidden ReLU (sparse-to-dense, fc1, ReLU) and count there.
  for (const auto& layer : head->layers()) {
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
