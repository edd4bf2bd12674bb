#include "evrace/detector/detector_model.hpp"

#include <fmt/core.h>

#include <stdexcept>

#include "evrace/nn/linear.hpp"
#include "evrace/nn/model_file.hpp"

namespace evrace::detector {

namespace {

std::unique_ptr<nn::Model> build(const std::string& architecture, const nn::ModelConfig& config,
                                 const std::string& source) {
  if (architecture == "recurrent_detector" || architecture == "sparse_vgg") {
    return nn::make_model(architecture, config);
  }
  throw std::invalid_argument(fmt::format(
      "{}: architecture '{}' cannot run in the detector (it runs recurrent_detector or sparse_vgg)",
      source, architecture));
}

[[noreturn]] void rethrow_with_file(const std::filesystem::path& path, const std::exception& e) {
  const std::string what = e.what();
  if (what.rfind(path.string(), 0) == 0) throw std::runtime_error(what);
  throw std::runtime_error(fmt::format("{}: {}", path.string(), what));
}

}  // namespace

DetectorModel::DetectorModel(std::unique_ptr<nn::Model> model, int threads, std::string source)
    : model_(std::move(model)), source_(std::move(source)) {
  if (!model_) throw std::invalid_argument("DetectorModel: no model");
  recurrent_ = dynamic_cast<nn::RecurrentDetector*>(model_.get());
  vgg_ = dynamic_cast<nn::SparseVgg*>(model_.get());
  if (recurrent_ == nullptr && vgg_ == nullptr) {
    throw std::invalid_argument(fmt::format(
        "{}: architecture '{}' cannot run in the detector (it runs recurrent_detector or sparse_vgg)",
        source_, model_->architecture()));
  }
  if (model_->config().input_channels != 2) {
    throw std::invalid_argument(fmt::format(
        "{}: the model takes {} input channels; the detector feeds 2 ([off, on] counts)", source_,
        model_->config().input_channels));
  }
  if (threads < 1) throw std::invalid_argument(fmt::format("DetectorModel: threads = {} (>= 1)", threads));
  if (threads > 1) pool_ = std::make_unique<nn::ThreadPool>(threads);
  parameter_count_ = model_->parameter_count();
  nn::use_half_weights(recurrent_ != nullptr ? recurrent_->head() : vgg_->head());
}

int DetectorModel::half_weight_layers() const {
  int n = 0;
  for (const auto& layer : (recurrent_ != nullptr ? recurrent_->head() : vgg_->head()).layers()) {
    const auto* linear = dynamic_cast<const nn::Linear*>(layer.get());
    n += linear != nullptr && linear->half_weights_active() ? 1 : 0;
  }
  return n;
}

std::vector<float> DetectorModel::forward(const nn::Tensor& input) {
  nn::RunOptions run;
  run.pool = pool_.get();
  const nn::Tensor out = recurrent_ != nullptr ? recurrent_->forward(input, state_, run)
                                               : vgg_->forward(input, run);
  return std::vector<float>(out.values.data(), out.values.data() + out.values.cols());
}

void DetectorModel::reset_state() { state_.reset(); }

nn::YoloGeometry DetectorModel::geometry() const {
  return model_->config().yolo_geometry();
}

std::unique_ptr<DetectorModel> load_detector_model(const std::filesystem::path& path, int threads) {
  const nn::ModelFileHeader header = nn::read_model_header(path);
  std::unique_ptr<nn::Model> model;
  try {
    model = build(header.architecture, header.config, path.string());
  } catch (const std::invalid_argument& e) {
    rethrow_with_file(path, e);  // e.g. a plane too small for the grid
  }
  if (header.config.boxes_per_cell != nn::YoloGeometry::kBoxes || header.config.classes != 1) {
    throw std::runtime_error(fmt::format(
        "{}: {} boxes per cell and {} classes; the detector decodes 2 boxes and 1 class per cell",
        path.string(), header.config.boxes_per_cell, header.config.classes));
  }
  nn::load_model(path, *model);
  try {
    return std::make_unique<DetectorModel>(std::move(model), threads, path.string());
  } catch (const std::invalid_argument& e) {
    rethrow_with_file(path, e);
  }
}

std::unique_ptr<DetectorModel> random_detector_model(uint64_t seed, int threads,
                                                     const nn::ModelConfig& config,
                                                     const std::string& architecture) {
  const std::string source = fmt::format("random-init seed {}", seed);
  std::unique_ptr<nn::Model> model = build(architecture, config, source);
  model->initialize(seed);
  return std::make_unique<DetectorModel>(std::move(model), threads, source);
}

}  // namespace evrace::detector
