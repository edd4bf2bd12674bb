// `evrace model info FILE`: what a model file holds and asks of its caller (architecture, sizes,
// parameters, storage, the metadata contract); `evrace model stamp FILE -o OUT --set KEY=VALUE`:
// the same weights, bit for bit, with metadata set (an old version-1 file becomes version 2).
#include <algorithm>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "commands.hpp"
#include "evrace/detector/model_contract.hpp"
#include "evrace/nn/architecture_registry.hpp"
#include "evrace/nn/model_file.hpp"

namespace evrace::tools {

namespace {

namespace fs = std::filesystem;

void print_info(const std::string& path) {
  const nn::ModelFileHeader h = nn::read_model_header(path);
  const detector::ModelContract c = detector::contract_from_metadata(h.metadata, h.format_version, path);
  int64_t values = 0, halves = 0;
  for (const nn::ModelFileTensor& t : h.tensors) {
    values += t.rows * t.cols;
    if (t.dtype == nn::StorageType::kFloat16) halves += t.rows * t.cols;
  }
  const nn::ModelConfig& m = h.config;
  fmt::print("{}: evrace model file version {}\n", path, h.format_version);
  fmt::print("  architecture     {}\n", h.architecture);
  fmt::print("  plane            {} x {} (rows x cols), {} input channels, grid {} x {}\n", m.rows, m.cols,
             m.input_channels, m.grid_rows(), m.grid_cols());
  fmt::print("  channels         {}/{}/{}/{}/{}, reduce {}, hidden {}\n", m.channels[0], m.channels[1], m.channels[2],
             m.channels[3], m.channels[4], m.reduce_channels, m.hidden_features);
  fmt::print("  tensors          {} ({} values, {} stored as fp16)\n", h.tensors.size(), values, halves);
  fmt::print("  contract         {}\n", c.from_file ? "from the file's metadata"
                                                    : "none recorded (version 1): the defaults below, sensor not checked");
  fmt::print("    window_events              {}\n", c.window_events);
  fmt::print("    plane_mapping              {}\n", detector::plane_mapping_name(c.plane_mapping));
  fmt::print("    sensor                     {}\n",
             c.sensor.known() ? fmt::format("{}x{}", c.sensor.width, c.sensor.height) : std::string("not recorded"));
  fmt::print("    confidence_threshold       {} (offline, evaluation)\n", c.confidence_threshold);
  fmt::print("    live_confidence_threshold  {}\n", c.live_confidence_threshold);
  fmt::print("    nms_iou                    {}\n", c.nms_iou);
  fmt::print("    label_policy               {}\n", events::label_policy_name(c.label_policy));
  fmt::print("    recipe                     {}\n", c.recipe.empty() ? "-" : c.recipe);
  fmt::print("    training_data              {}\n", c.training_data.empty() ? "-" : c.training_data);
}

void stamp(const std::string& in, const std::string& out, const std::vector<std::string>& sets) {
  if (fs::exists(out) && fs::equivalent(in, out)) {
    throw std::runtime_error(fmt::format("{}: -o names the input file; write a new file", out));
  }
  const nn::ModelFileHeader h = nn::read_model_header(in);
  // Start from the contract the file has (defaults for version 1), then apply the --set values.
  nn::ModelMetadata metadata =
      detector::to_metadata(detector::contract_from_metadata(h.metadata, h.format_version, in));
  if (h.format_version < 2) metadata.erase("label_policy");  // unknown: must be said with --set
  for (const std::string& kv : sets) {
    const size_t eq = kv.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw std::invalid_argument(fmt::format("--set '{}': expected KEY=VALUE", kv));
    }
    metadata[kv.substr(0, eq)] = kv.substr(eq + 1);
  }
  if (metadata.count("label_policy") == 0) {
    throw std::invalid_argument(fmt::format(
        "{} records no label policy (a version-1 file); say which labels it was trained on with "
        "--set label_policy=inside|nearest|interpolate",
        in));
  }
  (void)detector::contract_from_metadata(metadata, nn::kModelFormatVersion, "--set");  // every value checked
  std::unique_ptr<nn::Model> model = nn::make_model(h.architecture, h.config);
  nn::load_model(in, *model);
  // save_model stores every parameter in one type (buffers always fp32): any fp16 tensor means
  // the parameters were halves, and they are written as halves again (lossless).
  const bool all_half = std::any_of(h.tensors.begin(), h.tensors.end(),
                                    [](const nn::ModelFileTensor& t) { return t.dtype == nn::StorageType::kFloat16; });
  nn::save_model(out, *model, all_half ? nn::StorageType::kFloat16 : nn::StorageType::kFloat32, metadata);
  fmt::print("wrote {} ({} parameters as {})\n", out, h.architecture, all_half ? "fp16" : "fp32");
  print_info(out);
}

}  // namespace

void register_model(CLI::App& app) {
  CLI::App* cmd = app.add_subcommand("model", "Model files: what they hold and what they ask of their caller");
  cmd->require_subcommand(1);
  auto info_path = std::make_shared<std::string>();
  CLI::App* info = cmd->add_subcommand("info", "Architecture, sizes, storage and the metadata contract of a model file");
  info->add_option("FILE", *info_path, "Model file (.evnn)")->required()->check(CLI::ExistingFile);
  info->callback([info_path] { print_info(*info_path); });

  struct StampCli {
    std::string in, out;
    std::vector<std::string> sets;
  };
  auto s = std::make_shared<StampCli>();
  CLI::App* st = cmd->add_subcommand(
      "stamp", "Write the same weights with metadata set (keys: window_events, plane_mapping, sensor_width, "
               "sensor_height, confidence_threshold, live_confidence_threshold, nms_iou, label_policy, recipe, "
               "training_data)");
  st->add_option("FILE", s->in, "Model file (.evnn)")->required()->check(CLI::ExistingFile);
  st->add_option("-o,--out", s->out, "Output model file")->required();
  st->add_option("--set", s->sets, "KEY=VALUE (repeatable)");
  st->callback([s] { stamp(s->in, s->out, s->sets); });
}

}  // namespace evrace::tools
