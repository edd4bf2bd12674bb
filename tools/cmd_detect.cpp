// evrace detect: the gate detector.
//   evrace detect RECORDING [-o OUT_STEM]   offline over a .dat/.raw/.txt file: <OUT>_bbox.npy
//                                           (N-AU-DR layout) + <OUT>.json
//   evrace detect [--params F]              live: subscribe EventPacket, publish
//                                           Detection2DArray until Ctrl-C (one status line/s)
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <fmt/core.h>

#include "commands.hpp"
#include "node_cli.hpp"
#include "evrace/core/clock.hpp"
#include "evrace/core/shutdown.hpp"
#include "evrace/detector/detector_config.hpp"
#include "evrace/detector/detector_model.hpp"
#include "evrace/detector/detector_node.hpp"
#include "evrace/detector/offline_detect.hpp"
#include "evrace/driver/driver_params.hpp"
#include "evrace/nn/allocator_tuning.hpp"
#include "progress.hpp"

namespace evrace::tools {

namespace {

namespace fs = std::filesystem;

struct DetectOptions {
  std::string recording;
  std::string out_stem;
  std::string json;
  std::string params_file;
  std::vector<std::string> overrides;
  std::string model;
  long long random_init = -1;
  int threads = 0;
  double threshold = -1;
  std::string plane_mode;
  unsigned sensor_width = 0;
  unsigned sensor_height = 0;
  bool reset_on_gap = false;
  std::string ns = "/";
  std::vector<std::string> remaps;
  std::string qos_file;
  double duration_s = 0;
  bool quiet = false;
  bool progress = false;
  bool no_progress = false;
};

std::vector<std::string> to_overrides(const DetectOptions& o) {
  std::vector<std::string> out = o.overrides;
  if (!o.model.empty()) out.push_back("model:=" + driver::yaml_quote(o.model));
  if (o.threads > 0) out.push_back(fmt::format("threads:={}", o.threads));
  if (!o.plane_mode.empty()) out.push_back("plane_mode:=" + o.plane_mode);
  return out;
}

std::unique_ptr<detector::DetectorModel> make_model(const DetectOptions& o,
                                                    const detector::DetectorConfig& config) {
  if (o.random_init >= 0) {
    fmt::print(stderr,
               "WARNING: --random-init {}: the paper network with RANDOM weights; its detections "
               "are meaningless (development and demos only)\n",
               o.random_init);
    return detector::random_detector_model(static_cast<uint64_t>(o.random_init), config.threads);
  }
  return detector::load_detector_model(detector::resolve_model_path(config.model), config.threads);
}

// "<dir>/<name>_td.dat" -> "<name>_det" in the working directory (never next to the recording's
// ground truth <name>_bbox.npy).
std::string default_out_stem(const fs::path& recording) {
  std::string stem = recording.stem().string();
  if (stem.size() > 3 && stem.compare(stem.size() - 3, 3, "_td") == 0) stem.resize(stem.size() - 3);
  return stem + "_det";
}

void run_offline_detect(const DetectOptions& o, detector::DetectorConfig config) {
  const fs::path recording(o.recording);
  const std::string stem = o.out_stem.empty() ? default_out_stem(recording) : o.out_stem;
  const fs::path npy = stem + "_bbox.npy";
  const fs::path json = o.json.empty() ? fs::path(stem + ".json") : fs::path(o.json);
  std::string truth = recording.stem().string();
  if (truth.size() > 3 && truth.compare(truth.size() - 3, 3, "_td") == 0) truth.resize(truth.size() - 3);
  const fs::path truth_npy = recording.parent_path() / (truth + "_bbox.npy");
  if (fs::exists(truth_npy) && fs::exists(npy) && fs::equivalent(truth_npy, npy)) {
    throw std::runtime_error(fmt::format("{}: refusing to overwrite the recording's ground truth; "
                                         "choose another -o OUT_STEM", npy.string()));
  }
  auto model = make_model(o, config);
  config = detector::resolve_config(config, *model);  // the model file's window, mapping and thresholds
  const double threshold = o.threshold >= 0 ? o.threshold : config.offline_confidence_threshold;

  detector::OfflineOptions options;
  options.recording = recording;
  options.sensor = {o.sensor_width, o.sensor_height};
  options.reset_on_time_jump = o.reset_on_gap;
  ProgressBar bar(fmt::format("detecting {}", recording.filename().string()),
                  fs::is_regular_file(recording) ? fs::file_size(recording) : 0,
                  ProgressBar::Unit::Bytes, progress_mode(o.progress, o.no_progress));
  options.progress = [&bar](uint64_t done, uint64_t) { bar.update(done); };
  const detector::OfflineRun run = detector::run_offline(*model, config, threshold, options);
  bar.finish();
  detector::write_offline_outputs(run, npy, json);
  const detector::OfflineSummary& s = run.summary;
  fmt::print("evrace detect: {} ({}x{}): {} events, {} windows of {} events ({} trailing events "
             "dropped), {} detections in {} windows (threshold {}, plane {}); time jumps {}, state "
             "resets {}; {:.1f} s, {:.2f} ms/window ({} {}, {} thread{})\n",
             s.recording, s.sensor.width, s.sensor.height, s.events, s.windows, config.window_events,
             s.trailing_events, s.detections, s.windows_with_detections, s.confidence_threshold,
             s.plane_mode, s.time_jumps, s.sequence_resets, s.seconds, s.ms_per_window(),
             s.architecture, s.model, s.threads, s.threads == 1 ? "" : "s");
  fmt::print("  wrote {} and {}\n", npy.string(), json.string());
}

void run_live_detect(const DetectOptions& o, detector::DetectorConfig config) {
  core::ShutdownSignal shutdown;
  auto model = make_model(o, config);
  config = detector::resolve_config(config, *model);
  if (o.threshold >= 0) {
    config.confidence_threshold = o.threshold;
    config.explicit_keys.insert("confidence_threshold");
  }
  detector::DetectorNodeOptions node_options;
  node_options.participant.ns = o.ns;
  node_options.participant.remaps = o.remaps;
  node_options.participant.profiles_file = o.qos_file;
  detector::DetectorNode node(config, std::move(model), node_options);
  fmt::print("evrace detect: {} ({}), {} thread(s), threshold {}, plane {}\n", node.model().source(),
             node.model().architecture(), config.threads, config.confidence_threshold, config.plane_mode);
  fmt::print("  subscribes {} (event_camera_msgs/msg/EventPacket), publishes {} "
             "(vision_msgs/msg/Detection2DArray) and /diagnostics; Ctrl-C stops\n",
             node.input_topic(), node.output_topic());
  std::fflush(stdout);
  node.start();
  const int64_t start = core::monotonic_ns();
  detector::DetectorNodeCounters last{};
  const auto period = std::chrono::duration_cast<std::chrono::nanoseconds>(
      std::chrono::duration<double>(config.diagnostics_period_s));
  while (shutdown.wait_for(period)) {
    const int64_t now = core::monotonic_ns();
    const detector::DetectorNodeCounters c = node.counters();
    const core::StatsSnapshot w = node.take_latency_window();
    if (!o.quiet) {
      if (c.intake.packets == 0) {
        fmt::print("[detect {:7.1f} s] waiting for packets (publishers matched: {})\n",
                   static_cast<double>(now - start) * 1e-9, node.matched_publishers());
      } else {
        fmt::print("[detect {:7.1f} s] {:6.1f} windows/s | dropped {} | latency p50 {:.1f} p99 {:.1f} "
                   "max {:.1f} ms | detections {} | resets {} | lost packets {} | subscribers {}\n",
                   static_cast<double>(now - start) * 1e-9, w.rate_hz, c.dropped - last.dropped,
                   w.latency_p50_ms, w.latency_p99_ms, w.latency_max_ms, c.detections - last.detections,
                   c.sequence_resets - last.sequence_resets, c.intake.seq_gaps - last.intake.seq_gaps,
                   node.matched_subscribers());
      }
      std::fflush(stdout);
    }
    last = c;
    if (o.duration_s > 0 && static_cast<double>(now - start) * 1e-9 >= o.duration_s) break;
  }
  node.stop();
  const detector::DetectorNodeCounters c = node.counters();
  const core::StatsSnapshot run = node.total_latency();
  const core::StatsSnapshot input = node.total_input_latency();
  fmt::print("evrace detect: {} packets, {} events, {} windows: processed {}, dropped {} (latest "
             "wins); {} detections; state resets {}; lost packets {}, unknown encoding {}, decode "
             "drops {}, inference errors {}, publish failures {}\n",
             c.intake.packets, c.intake.events, c.windows_completed, c.processed, c.dropped,
             c.detections, c.sequence_resets, c.intake.seq_gaps, c.intake.unknown_encoding,
             c.intake.decode_drops, c.inference_errors, c.publish_failures);
  if (run.window_count > 0) {
    fmt::print("  latency: last event -> window complete (source and transport) p50 {:.2f} p99 {:.2f} ms; "
               "complete -> published (queue and inference) p50 {:.2f} p99 {:.2f} ms over {} windows\n",
               input.latency_p50_ms, input.latency_p99_ms, run.latency_p50_ms, run.latency_p99_ms,
               run.window_count);
  }
}

void run_detect(const DetectOptions& o) {
  nn::tune_allocator_for_inference();
  const std::string params_file = params_file_or_default(o.params_file, "detector");
  const detector::DetectorConfig config = detector::load_detector_config(params_file, to_overrides(o));
  if (o.recording.empty()) {
    run_live_detect(o, config);
  } else {
    run_offline_detect(o, config);
  }
}

}  // namespace

void register_detect(CLI::App& app) {
  auto options = std::make_shared<DetectOptions>();
  CLI::App* cmd = app.add_subcommand(
      "detect",
      "Gate detector: offline over RECORDING (writes <OUT>_bbox.npy + <OUT>.json), or without "
      "RECORDING live over DDS (EventPacket in, vision_msgs/Detection2DArray out)");
  cmd->add_option("RECORDING", options->recording,
                  "Recording to run over (.dat, .raw EVT 2.0/3.0, .txt); none = live participant");
  cmd->add_option("-o,--out", options->out_stem,
                  "Offline: output stem, writes OUT_bbox.npy and OUT.json (default <name>_det in "
                  "the working directory)");
  cmd->add_option("--json", options->json, "Offline: JSON report path (default OUT.json)");
  cmd->add_option("--params", options->params_file,
                  "Parameter file (ROS 2 layout, node 'detector'); default params/detector.yaml if present");
  cmd->add_option("-p,--param", options->overrides, "Override a parameter: key:=value (repeatable)");
  cmd->add_option("--model", options->model,
                  "Model file (.evnn; default models/gate_detector.evnn, the shipped model)");
  cmd->add_option("--random-init", options->random_init,
                  "Use the paper network with random weights from this seed instead of a model "
                  "file (meaningless detections: development only)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--threads", options->threads, "Inference threads (default: the params file's)")
      ->check(CLI::Range(1, 256));
  cmd->add_option("--threshold", options->threshold,
                  "Confidence threshold (default: confidence_threshold live, "
                  "offline_confidence_threshold offline)")
      ->check(CLI::Range(0.0, 1.0));
  cmd->add_option("--plane-mode", options->plane_mode,
                  "Sensor -> network plane: pad (no resampling) or resize (the reference's stretch)")
      ->check(CLI::IsMember({"pad", "resize"}));
  cmd->add_option("--sensor-width", options->sensor_width,
                  "Offline: sensor width [px] for files that declare none (.txt)");
  cmd->add_option("--sensor-height", options->sensor_height,
                  "Offline: sensor height [px] for files that declare none (.txt)");
  cmd->add_flag("--reset-on-gap", options->reset_on_gap,
                "Offline: reset the recurrent state at pauses longer than max_gap_ms (live "
                "behaviour; default: one sequence per file, as the paper's evaluation)");
  cmd->add_option("--ns", options->ns, "Live: ROS namespace of the node");
  cmd->add_option("--remap", options->remaps, "Live: ROS remapping from:=to (repeatable)");
  cmd->add_option("--qos-file", options->qos_file,
                  "Live: Fast DDS XML profiles (default params/qos/evrace_qos.xml)");
  cmd->add_option("--duration-s", options->duration_s, "Live: stop after this many seconds (0 = until Ctrl-C)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--quiet", options->quiet, "Live: no per-second status lines");
  cmd->add_flag("--progress", options->progress, "Offline: show the progress bar even when not a terminal");
  cmd->add_flag("--no-progress", options->no_progress, "Offline: never show the progress bar");
  cmd->callback([options] { run_detect(*options); });
}

}  // namespace evrace::tools
