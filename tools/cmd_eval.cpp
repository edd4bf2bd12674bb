// `evrace eval`: average precision of one or more detector models over a data set folder, with
// the paper's Table I (per light level) and Table II (AP/TP/FP per model) (SPEC.md section 7).
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "commands.hpp"
#include "evrace/detector/detector_model.hpp"
#include "evrace/detector/model_contract.hpp"
#include "evrace/events/window_truth.hpp"
#include "evrace/nn/model_file.hpp"
#include "evrace/nn/allocator_tuning.hpp"
#include "evrace/nn/models.hpp"
#include "evrace/train/reports.hpp"
#include "progress.hpp"

namespace evrace::tools {

namespace {

namespace fs = std::filesystem;
namespace tr = evrace::train;

struct EvalCli {
  std::vector<std::string> models;
  std::string data;
  double threshold = -1;  // < 0: the model file's
  double nms = -1;
  bool reference_compatible = false;
  std::string json;
  std::string pr_png;
  std::string size_png;
  size_t window_events = 0;  // 0: the model file's
  std::string mapping;       // "": the model file's
  std::string labels = "interpolate";
  uint64_t max_windows = 0;
  int threads = 2;
  bool per_recording = false;
  bool float_weights = false;
  bool progress = false;
  bool no_progress = false;
};

// The options as the first model's file asks (window, mapping, thresholds), with what the
// command line sets explicitly; every model of a comparison must take the same window and mapping.
tr::EvalOptions resolve_options(const EvalCli& c) {
  std::vector<detector::ModelContract> contracts;
  for (const std::string& path : c.models) {
    const nn::ModelFileHeader h = nn::read_model_header(path);
    contracts.push_back(detector::contract_from_metadata(h.metadata, h.format_version, path));
  }
  const detector::ModelContract& first = contracts.front();
  tr::EvalOptions o;
  o.confidence_threshold = c.threshold >= 0 ? c.threshold : first.confidence_threshold;
  o.nms_iou_threshold = c.nms >= 0 ? c.nms : first.nms_iou;
  o.windows.window_events = c.window_events > 0 ? c.window_events : first.window_events;
  o.windows.mapping = first.plane_mapping;
  if (!c.mapping.empty()) o.windows.mapping = *detector::parse_plane_mapping(c.mapping);
  o.windows.labels = *events::parse_label_policy(c.labels);
  o.reference_compatible = c.reference_compatible;
  o.max_windows_per_recording = c.max_windows;
  for (size_t i = 0; i < contracts.size(); ++i) {
    if (!contracts[i].from_file) continue;  // no contract recorded: nothing to check
    detector::check_window_events(contracts[i], o.windows.window_events, c.models[i]);
    detector::check_plane_mapping(contracts[i], o.windows.mapping, c.models[i]);
  }
  return o;
}

void run(const EvalCli& c) {
  // A data set root evaluates its test/ split; any other folder is used as it is.
  const fs::path folder = fs::is_directory(fs::path(c.data) / "test") ? fs::path(c.data) / "test" : fs::path(c.data);
  const std::vector<tr::Recording> recordings = tr::scan_recordings(folder);
  const tr::EvalOptions o = resolve_options(c);
  nn::tune_allocator_for_inference();

  uint64_t total = 0;
  for (const tr::Recording& r : recordings) {
    const uint64_t n = tr::count_windows(r, o.windows.window_events);
    total += c.max_windows > 0 ? std::min(n, c.max_windows) : n;
  }
  std::vector<tr::EvalReport> reports;
  for (const std::string& path : c.models) {
    const std::string label = fs::path(path).parent_path().filename().string().empty()
                                  ? fs::path(path).filename().string()
                                  : fs::path(path).parent_path().filename().string() + "/" + fs::path(path).filename().string();
    ProgressBar bar(fmt::format("eval {}", label), total, ProgressBar::Unit::Items,
                    progress_mode(c.progress, c.no_progress), stderr, "windows");
    // The numbers of the detector as it runs: its fully connected layers on half weights where
    // the file's weights are halves (components/detector does the same after loading).
    const auto load = [&](int threads) { return detector::load_detector_model(path, threads, !c.float_weights); };
    reports.push_back(tr::evaluate_parallel(load, recordings, o, c.threads, label,
                                            [&](uint64_t done) { bar.update(done); }));
    bar.finish();
  }
  fmt::print("{} recordings in {}, {}; windows of {} events, plane {}, labels {}, threshold {}, NMS IoU {}\n",
             recordings.size(), folder.string(),
             c.reference_compatible ? "reference-compatible (ranked by class logit, windows without truth not scored)"
                                    : "every window scored, ranked by confidence",
             o.windows.window_events, detector::plane_mapping_name(o.windows.mapping),
             events::label_policy_name(o.windows.labels), o.confidence_threshold, o.nms_iou_threshold);
  if (c.per_recording) {
    for (const tr::EvalReport& r : reports) fmt::print("{}\n", tr::recording_table(r));
  }
  fmt::print("{}\n{}\n{}", tr::table_one(reports), tr::table_two(reports), tr::size_table(reports, o.confidence_threshold));
  if (!c.json.empty()) {
    std::ofstream f(c.json);
    f << tr::report_json(reports, o) << "\n";
    if (!f) throw std::runtime_error(fmt::format("cannot write {}", c.json));
    fmt::print("wrote {}\n", c.json);
  }
  if (!c.pr_png.empty()) {
    tr::write_pr_curves(c.pr_png, reports);
    fmt::print("wrote {}\n", c.pr_png);
  }
  if (!c.size_png.empty()) {
    tr::write_size_curves(c.size_png, reports, o.confidence_threshold);
    fmt::print("wrote {}\n", c.size_png);
  }
}

}  // namespace

void register_eval(CLI::App& app) {
  auto c = std::make_shared<EvalCli>();
  CLI::App* cmd = app.add_subcommand("eval", "Average precision (VOC, IoU 0.5) of detector models over recordings");
  cmd->add_option("--model", c->models, "Model file (.evnn); repeat for a Table II comparison")->required();
  cmd->add_option("--data", c->data, "Folder of recordings (a data set root: its test/ split)")->required();
  cmd->add_option("--threshold", c->threshold, "Keep boxes with confidence above this (default: the model file's, 0.3)")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--nms", c->nms, "NMS IoU threshold (default: the model file's)")->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--labels", c->labels,
                  "Truth of a window: interpolate (default: each track at the window's middle), nearest (the tick "
                  "nearest the middle) or inside (the old rule: ticks inside the window only; re-scores old figures)")
      ->check(CLI::IsMember({"interpolate", "nearest", "inside"}));
  cmd->add_flag("--reference-compatible", c->reference_compatible,
                "Reproduce the reference code: rank by the raw class logit, skip windows without truth");
  cmd->add_option("--json", c->json, "Write the full report (per model, light level and recording) as JSON");
  cmd->add_option("--pr-png", c->pr_png, "Write the precision/recall curves as PNG");
  cmd->add_option("--size-png", c->size_png, "Write recall and precision by box size as PNG");
  cmd->add_option("--window-events", c->window_events,
                  "Events per window (default: the model file's; another value is an error for a model that records one)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--mapping", c->mapping, "Sensor to network plane: pad or resize (default: the model file's)")
      ->check(CLI::IsMember({"pad", "resize"}));
  cmd->add_option("--max-windows", c->max_windows, "At most N windows per recording (0: all)");
  cmd->add_option("--threads", c->threads, "Threads (default 2): recordings are scored side by side, each by its own copy of the model; the same results for any count")->check(CLI::PositiveNumber);
  cmd->add_flag("--per-recording", c->per_recording, "Also print AP/TP/FP per recording");
  cmd->add_flag("--float-weights", c->float_weights,
                "Fully connected layers on fp32 weights even where the file's are halves (the detector runs halves)");
  cmd->add_flag("--progress", c->progress, "Show the progress bar even when stderr is not a terminal");
  cmd->add_flag("--no-progress", c->no_progress, "Never show the progress bar");
  cmd->callback([c] { run(*c); });
}

}  // namespace evrace::tools
