#include "evrace/detector/detector_model.hpp"

#include <fmt/core.h>

#include <stdexcept>

#include "evrace/nn/architecture_registry.hpp"
#include "evrace/nn/linear.hpp"
#include "evrace/nn/model_file.hpp"

namespace evrace::detector {

namespace {

[[noreturn]] void rethrow_with_file(const std::filesystem::path& path, const std::exception& e) {
  const std::string what = e.what();
  if (what.rfind(path.string(), 0) == 0) throw std::runtime_error(what);
  throw std::runtime_error(fmt::format("{}: {}", path.string(), what));
}

}  // namespace

DetectorModel::DetectorModel(std::unique_ptr<nn::WindowNetwork> model, int threads, std::string source,
                             bool half_weights)
    : owned_(std::move(model)), model_(owned_.get()), source_(std::move(source)) {
  check_and_start(threads);
  if (half_weights) nn::use_half_weights(model_->head());
}

DetectorModel::DetectorModel(nn::WindowNetwork& borrowed, int threads, std::string source)
    : model_(&borrowed), source_(std::move(source)) {
  // Counting the parameters takes parameters(), which drops half weight copies the owner made
  // (bench detector's): they are made again, as the owner had them.
  const bool had_half_weights = half_weight_layers() > 0;
  check_and_start(threads);
  if (had_half_weights) nn::use_half_weights(model_->head());
}

void DetectorModel::check_and_start(int threads) {
  if (model_ == nullptr) throw std::invalid_argument("DetectorModel: no model");
  const nn::ModelConfig& c = model_->config();
  if (c.input_channels != 2) {
    throw std::invalid_argument(fmt::format(
        "{}: the model takes {} input channels; the detector feeds 2 ([off, on] counts)", source_, c.input_channels));
  }
  if (c.boxes_per_cell != nn::YoloGeometry::kBoxes || c.classes != 1) {
    throw std::invalid_argument(fmt::format(
        "{}: {} boxes per cell and {} classes; the detector decodes 2 boxes and 1 class per cell", source_,
        c.boxes_per_cell, c.classes));
  }
  if (threads < 1) throw std::invalid_argument(fmt::format("DetectorModel: threads = {} (>= 1)", threads));
  if (threads > 1) pool_ = std::make_unique<nn::ThreadPool>(threads);
  parameter_count_ = model_->parameter_count();
}

int DetectorModel::half_weight_layers() const {
  int n = 0;
  for (const auto& layer : model_->head().layers()) {
    const auto* linear = dynamic_cast<const nn::Linear*>(layer.get());
    n += linear != nullptr && linear->half_weights_active() ? 1 : 0;
  }
  return n;
}

std::vector<float> DetectorModel::forward(const nn::Tensor& input) {
  nn::RunOptions run;
  run.pool = pool_.get();
  run.profile = profile_;
  const nn::Tensor out = model_->forward(input, state_, run);
  return std::vector<float>(out.values.data(), out.values.data() + out.values.cols());
}

void DetectorModel::reset_state() { state_.reset(); }

std::unique_ptr<DetectorModel> load_detector_model(const std::filesystem::path& path, int threads, bool half_weights) {
  const nn::ModelFileHeader header = nn::read_model_header(path);
  std::unique_ptr<nn::WindowNetwork> model;
  try {
    model = nn::make_window_network(header.architecture, header.config);
  } catch (const std::invalid_argument& e) {
    rethrow_with_file(path, e);  // not a window network, or a plane too small for the grid
  }
  const ModelContract contract = contract_from_metadata(header.metadata, header.format_version, path.string());
  nn::load_model(path, *model);
  try {
    auto detector = std::make_unique<DetectorModel>(std::move(model), threads, path.string(), half_weights);
    detector->set_contract(contract);
    return detector;
  } catch (const std::invalid_argument& e) {
    rethrow_with_file(path, e);
  }
}

std::unique_ptr<DetectorModel> random_detector_model(uint64_t seed, int threads,
                                                     const nn::ModelConfig& config,
                                                     const std::string& architecture) {
  const std::string source = fmt::format("random-init seed {}", seed);
  std::unique_ptr<nn::WindowNetwork> model;
  try {
    model = nn::make_window_network(architecture, config);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format("{}: {}", source, e.what()));
  }
  model->initialize(seed);
  return std::make_unique<DetectorModel>(std::move(model), threads, source);
}

}  // namespace evrace::detector
