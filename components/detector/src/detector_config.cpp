#include "evrace/detector/detector_config.hpp"

#include <fmt/core.h>

#include <stdexcept>

#include "evrace/core/params.hpp"

namespace evrace::detector {

DetectorConfig load_detector_config(core::ParamFile& file) {
  DetectorConfig c;
  const auto note = [&c](const char* key, bool present) {
    if (present) c.explicit_keys.insert(key);
  };
  note("model", file.get("model", c.model));
  note("window_events", file.get("window_events", c.window_events, core::Range{1, 1'000'000}));
  note("plane_mode", file.get("plane_mode", c.plane_mode, {"pad", "resize"}));
  note("confidence_threshold", file.get("confidence_threshold", c.confidence_threshold, core::Range{0, 1}));
  note("offline_confidence_threshold",
       file.get("offline_confidence_threshold", c.offline_confidence_threshold, core::Range{0, 1}));
  note("nms_iou", file.get("nms_iou", c.nms_iou, core::Range{0, 1}));
  file.get("threads", c.threads, core::Range{1, 256});
  file.get("max_gap_ms", c.max_gap_ms, core::Range{0.001, 3.6e6});
  file.get("reset_on_drop", c.reset_on_drop);
  file.get("window_queue", c.window_queue, {"latest", "lossless"});
  file.get("input_topic", c.input_topic);
  file.get("output_topic", c.output_topic);
  file.get("diagnostics_period_s", c.diagnostics_period_s, core::Range{0.01, 3600});
  if (c.model.empty()) {
    throw core::ParamError(fmt::format("{}: detector.model is empty (a model file path)", file.source()));
  }
  file.finish();
  return c;
}

DetectorConfig load_detector_config(const std::string& path,
                                    const std::vector<std::string>& overrides) {
  core::ParamFile file = path.empty() ? core::ParamFile::empty("detector")
                                      : core::ParamFile::load(path, "detector");
  file.apply_overrides(overrides);
  return load_detector_config(file);
}

std::filesystem::path resolve_model_path(const std::string& model) {
  return resolve_model_path(model, EVRACE_SOURCE_DIR);
}

std::filesystem::path resolve_model_path(const std::string& model, const std::filesystem::path& source_dir) {
  const std::filesystem::path p(model);
  if (std::filesystem::is_regular_file(p)) return p;
  std::filesystem::path in_tree;
  if (p.is_relative()) {
    in_tree = source_dir / p;
    if (std::filesystem::is_regular_file(in_tree)) return in_tree;
  }
  const std::string tried =
      in_tree.empty() ? p.string() : fmt::format("{} (nor {})", p.string(), in_tree.string());
  if (model == DetectorConfig{}.model) {
    throw std::runtime_error(fmt::format(
        "model file {} not found: the trained gate detector ships in the source tree as {} (see "
        "docs/MODEL.md); pass one with --model FILE (or -p model:=FILE), or --random-init SEED for a "
        "random network",
        tried, DetectorConfig{}.model));
  }
  throw std::runtime_error(fmt::format("model file {} not found", tried));
}

}  // namespace evrace::detector
