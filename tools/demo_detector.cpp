// evrace demo: the gate detector over a simulated recording through the DDS stack (see
// demo_detector.hpp).
#include "demo_detector.hpp"
#include "node_cli.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <span>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include <fmt/core.h>

#include "demo_pictures.hpp"
#include "demo_tally.hpp"
#include "demo_truth.hpp"
#include "demo_viewer.hpp"
#include "evrace/core/clock.hpp"
#include "evrace/core/shutdown.hpp"
#include "evrace/core/stats.hpp"
#include "evrace/detector/detector_config.hpp"
#include "evrace/detector/detection_pipeline.hpp"
#include "evrace/detector/detector_model.hpp"
#include "evrace/detector/detector_node.hpp"
#include "evrace/driver/driver_node.hpp"
#include "evrace/driver/driver_params.hpp"
#include "evrace/nn/allocator_tuning.hpp"
#include "evrace/sim/dataset.hpp"
#include "evrace/sim/sim_source.hpp"

namespace evrace::tools {

namespace {

namespace fs = std::filesystem;

constexpr const char* kTrainHint =
    "train one with 'evrace datagen DATA --preset real-like' and 'evrace train --stage real-only-rnn "
    "--data DATA --out RUN', then pass --model RUN/model.evnn";

detector::DetectorConfig load_config(const DetectorDemoOptions& o) {
  const std::string params_file = params_file_or_default(o.params_file, "detector");
  std::vector<std::string> overrides = o.overrides;
  if (!o.model.empty()) overrides.push_back("model:=" + driver::yaml_quote(o.model));
  overrides.push_back(fmt::format("threads:={}", o.threads));
  return detector::load_detector_config(params_file, overrides);
}

// The parameters as they run with the model (window, mapping, thresholds from its file). The
// demo shows what the network proposes: the evaluation threshold (offline, 0.3) unless told
// otherwise; the robot's live threshold (0.6) hides every box of a weak model.
detector::DetectorConfig demo_config(const DetectorDemoOptions& o, detector::DetectorConfig config,
                                     const detector::DetectorModel& model) {
  config = detector::resolve_config(std::move(config), model);
  config.confidence_threshold = o.threshold >= 0 ? o.threshold : config.offline_confidence_threshold;
  config.explicit_keys.insert("confidence_threshold");
  return config;
}

// The model, checked against the simulated sensor; any problem is one line naming the file.
std::unique_ptr<detector::DetectorModel> load_model(const DetectorDemoOptions& o,
                                                    const detector::DetectorConfig& config,
                                                    events::Resolution sensor) {
  std::unique_ptr<detector::DetectorModel> model;
  if (o.random_init >= 0) {
    fmt::print(stderr, "WARNING: --random-init {}: the paper network with RANDOM weights; its "
               "detections are meaningless\n", o.random_init);
    model = detector::random_detector_model(static_cast<uint64_t>(o.random_init), config.threads);
  } else {
    try {
      model = detector::load_detector_model(detector::resolve_model_path(config.model), config.threads);
    } catch (const std::exception& e) {
      throw std::runtime_error(fmt::format("demo: {}; {}", e.what(), kTrainHint));
    }
  }
  try {
    detector::check_sensor(model->contract(), sensor, model->source());
    detector::make_plane_mapping(sensor, config.mapping_mode(), model->config());
  } catch (const std::exception& e) {
    throw std::runtime_error(fmt::format("demo: model {} does not fit the simulated {}x{} sensor: {}; {}",
                                         model->source(), sensor.width, sensor.height, e.what(), kTrainHint));
  }
  return model;
}

sim::RecordingPlan plan_recording(const DetectorDemoOptions& o) {
  sim::DatasetOptions d;
  d.preset = sim::Preset::RealLike;
  d.recordings = 1;
  d.duration_s = o.duration_s + 1;  // a second more than the run: the stream must not end first
  d.seed = o.seed;
  return sim::plan_dataset(d).front();
}

std::string box_text(const std::optional<detector::SensorDetection>& b) {
  if (!b) return "none";
  return fmt::format("{:.0f}x{:.0f} px at ({:.0f},{:.0f}) {:.2f}", b->w, b->h, b->x + b->w / 2,
                     b->y + b->h / 2, b->score);
}

double pct(const std::vector<double>& sorted, double p) { return core::percentile_nearest_rank(sorted, p); }

}  // namespace

void run_detector_demo(const DetectorDemoOptions& o) {
  nn::tune_allocator_for_inference();
  const sim::RecordingPlan plan = plan_recording(o);
  const events::Resolution sensor{plan.config.camera.width, plan.config.camera.height};
  const detector::DetectorConfig loaded = load_config(o);
  std::unique_ptr<detector::DetectorModel> model = load_model(o, loaded, sensor);
  const detector::DetectorConfig config = demo_config(o, loaded, *model);
  const std::string model_text = fmt::format("{}: {}, {} parameters, plane {}x{}", model->source(),
                                             model->architecture(), model->parameter_count(),
                                             model->config().rows, model->config().cols);

  const fs::path out_dir(o.out_dir);
  if (o.picture) {
    std::error_code ec;
    fs::create_directories(out_dir, ec);
    if (ec) throw std::runtime_error(fmt::format("demo: cannot create --out-dir {}: {}", out_dir.string(), ec.message()));
  }

  // The simulator's truth and event count come from the driver's thread through the observer.
  demo::TruthTrack truth(plan.config.sampling.label_rate_hz);
  std::atomic<uint64_t> simulated_events{0};
  auto source = std::make_unique<sim::SimSource>(
      plan.config, o.duration_s + 1,
      fmt::format("real-like data set seed {}, recording 0 '{}', light {}", o.seed, plan.stem, plan.light));
  source->set_chunk_observer([&truth, &simulated_events](std::span<const events::Event> e,
                                                         std::span<const events::Box> b, int64_t t_end) {
    simulated_events.fetch_add(e.size());
    truth.on_chunk(b, t_end);
  });

  core::ShutdownSignal shutdown;
  // Three participants in one process would hand samples over directly; switched off so that the
  // demo shows what separate processes see (the shared-memory transport).
  core::set_intraprocess_delivery(false);
  sim::register_sim_source();
  const driver::DriverParams driver_params = driver::load_driver_params("", {"source:=sim", "mode:=real_time"});
  driver::DriverNodeOptions driver_options;
  driver_options.participant.profiles_file = o.qos_file;
  driver::DriverNode driver_node(driver_params, std::move(source), driver_options);

  detector::DetectorNodeOptions detector_options;
  detector_options.participant.profiles_file = o.qos_file;
  detector::DetectorNode detector_node(config, std::move(model), detector_options);

  demo::DemoViewer::Options viewer_options;
  viewer_options.participant.node_name = "demo_viewer";
  viewer_options.participant.profiles_file = o.qos_file;
  viewer_options.events_topic = config.input_topic;
  viewer_options.detections_topic = config.output_topic;
  demo::DemoViewer viewer(viewer_options);

  demo::TallyOptions tally_options;
  tally_options.window_events = config.window_events;
  tally_options.duration_s = o.duration_s;
  tally_options.pictures = o.picture;
  tally_options.video = out_dir / "detections.avi";
  demo::DemoTally tally(tally_options, sensor);

  fmt::print("evrace demo: the gate detector on a simulated event camera, over Fast DDS, in this process\n");
  fmt::print("  driver    participant 'driver': {}\n", driver_node.source().name());
  fmt::print("            publishes {} (event_camera_msgs/msg/EventPacket, {}, {} us packets, real time), QoS '{}'\n",
             driver_node.topic(), driver_params.encoding, driver_params.period_us, driver_node.profile());
  fmt::print("  detector  participant 'detector': {} -> {} (vision_msgs/msg/Detection2DArray)\n",
             detector_node.input_topic(), detector_node.output_topic());
  fmt::print("            model {}\n", model_text);
  fmt::print("            {} events per window, threshold {}, {} thread{}, latest wins (a busy detector drops windows)\n",
             config.window_events, config.confidence_threshold, config.threads, config.threads == 1 ? "" : "s");
  fmt::print("            QoS: the profiles named after the topics, else '{}' in and '{}' out\n",
             detector_options.input_fallback_profile, detector_options.output_fallback_profile);
  fmt::print("  viewer    participant 'demo_viewer': {} QoS '{}', {} QoS '{}'\n", viewer.events_topic(),
             viewer.events_profile(), viewer.detections_topic(), viewer.detections_profile());
  fmt::print("  truth     the simulator's gate boxes every {} ms; a window is scored against the tick nearest\n",
             truth.period_ns() / 1'000'000);
  fmt::print("            its middle time (SPEC.md 5), IoU >= 0.5, greedy by score (TP / FP / missed)\n");
  fmt::print("  latency   status lines: the detector's, window complete -> published; summary: as the viewer sees it\n");
  fmt::print("  also try  'evrace echo' or 'evrace record' in another terminal while this runs; Ctrl-C stops\n\n");
  std::fflush(stdout);

  detector_node.start();  // creates its subscription
  const auto match_timeout = std::chrono::seconds(5);
  if (!driver_node.wait_for_matched(2, match_timeout) || !detector_node.wait_for_matched_subscribers(1, match_timeout) ||
      !viewer.wait_for_matched(match_timeout)) {
    fmt::print("  (not all matched after 5 s: check that shared memory and UDP on localhost are usable)\n");
  }
  driver_node.start();
  const int64_t start = core::monotonic_ns();
  detector_node.take_latency_window();
  int64_t last_status = start;
  int64_t next_status = start + 1'000'000'000;  // on whole seconds, so the lines do not drift
  uint64_t last_simulated = 0, last_streamed = 0, last_late = 0;
  detector::DetectorNodeCounters last{};
  auto drain = [&] {
    const double run_s = static_cast<double>(core::monotonic_ns() - start) * 1e-9;
    for (const demo::DetectionSample& s : viewer.take_detections()) tally.add(s, viewer, truth, run_s);
  };
  while (shutdown.wait_for(std::chrono::milliseconds(100))) {
    drain();
    const int64_t now = core::monotonic_ns();
    const double elapsed = static_cast<double>(now - start) * 1e-9;
    if (now >= next_status) {
      const double dt = static_cast<double>(now - last_status) * 1e-9;
      const uint64_t simulated = simulated_events.load(), streamed = driver_node.counters().events.load();
      const uint64_t late = driver_node.counters().late_packets.load();
      const detector::DetectorNodeCounters c = detector_node.counters();
      const core::StatsSnapshot w = detector_node.take_latency_window();
      // Late packets: the simulator fell behind real time (packets released > 1 ms after due).
      fmt::print("[demo {:4.0f} s] events sim {:.2f} streamed {:.2f} Mev/s, late packets {} | windows {} done {} "
                 "dropped {} | boxes {} | latency p50 {:.1f} p99 {:.1f} ms | largest {}\n",
                 elapsed, static_cast<double>(simulated - last_simulated) / dt * 1e-6,
                 static_cast<double>(streamed - last_streamed) / dt * 1e-6, late - last_late,
                 c.windows_completed - last.windows_completed,
                 c.processed - last.processed, c.dropped - last.dropped, c.detections - last.detections,
                 w.latency_p50_ms, w.latency_p99_ms,
                 box_text(tally.last() ? demo::largest_detection(tally.last()->detections) : std::nullopt));
      std::fflush(stdout);
      last = c;
      last_simulated = simulated;
      last_streamed = streamed;
      last_late = late;
      last_status = now;
      next_status += 1'000'000'000;
    }
    if (elapsed >= o.duration_s - 1e-3 || driver_node.finished()) break;
  }
  driver_node.stop();
  const double elapsed = static_cast<double>(core::monotonic_ns() - start) * 1e-9;
  // The window in inference and its message in flight.
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  detector_node.stop();
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  drain();
  tally.finish();
  if (driver_node.error()) std::rethrow_exception(driver_node.error());

  const detector::DetectorNodeCounters c = detector_node.counters();
  const demo::TallyTotals& t = tally.totals();
  const demo::ViewerTotals v = viewer.totals();
  if (o.picture && tally.last()) {
    const auto box = demo::largest_detection(tally.last()->detections);
    const std::vector<events::Event> last_events = tally.last_events(viewer);
    fmt::print("\nThe last window the viewer received ({} events, {}x{} sensor; o = largest detection: {}):\n",
               last_events.size(), sensor.width, sensor.height, box_text(box));
    fmt::print("{}", demo::ascii_window(last_events, sensor, box, 60, 22));
  }
  std::vector<double> latency = t.latency_ms;
  std::sort(latency.begin(), latency.end());
  const auto share = [](uint64_t a, uint64_t b) { return b > 0 ? 100.0 * static_cast<double>(a) / static_cast<double>(b) : 0.0; };
  fmt::print("\nSummary over {:.1f} s\n", elapsed);
  fmt::print("  events     {} simulated, {} published ({:.2f} Mev/s), driver late packets {}; viewer "
             "received {}, lost packets {}\n", simulated_events.load(), driver_node.counters().events.load(),
             static_cast<double>(driver_node.counters().events.load()) / elapsed * 1e-6,
             driver_node.counters().late_packets.load(), v.events, v.lost_packets);
  fmt::print("  windows    {} completed ({:.1f}/s), {} processed ({:.1f}/s), {} dropped (latest wins), "
             "state resets {}, inference errors {}\n", c.windows_completed,
             static_cast<double>(c.windows_completed) / elapsed, c.processed,
             static_cast<double>(c.processed) / elapsed, c.dropped, c.sequence_resets, c.inference_errors);
  fmt::print("  boxes      {} in {} windows received; a gate detected in {} of them ({:.1f} %)\n", t.boxes,
             t.windows, t.windows_with_gate, share(t.windows_with_gate, t.windows));
  std::vector<double> pipeline = t.pipeline_ms;
  std::sort(pipeline.begin(), pipeline.end());
  fmt::print("  latency    window's last packet at the viewer -> its detections at the viewer: p50 {:.1f} ms, "
             "p90 {:.1f} ms, p99 {:.1f} ms, max {:.1f} ms ({} windows)\n", pct(pipeline, 50), pct(pipeline, 90),
             pct(pipeline, 99), pipeline.empty() ? 0.0 : pipeline.back(), pipeline.size());
  fmt::print("             from the last event's due time (header.stamp; a driver behind real time adds to it): "
             "p50 {:.1f} ms, p99 {:.1f} ms, max {:.1f} ms\n", pct(latency, 50), pct(latency, 99),
             latency.empty() ? 0.0 : latency.back());
  const uint64_t tp = t.true_positives;
  fmt::print("  truth      {} windows scored, {} with a gate in view: TP {}, FP {}, missed {} "
             "(precision {:.2f}, recall {:.2f}, IoU 0.5)\n", t.windows_scored, t.windows_with_truth, tp,
             t.false_positives, t.missed, tp + t.false_positives > 0 ? static_cast<double>(tp) / static_cast<double>(tp + t.false_positives) : 0.0,
             tp + t.missed > 0 ? static_cast<double>(tp) / static_cast<double>(tp + t.missed) : 0.0);
  if (t.windows_timed_by_middle < t.windows_scored) {
    fmt::print("             ({} windows scored at their last event: the viewer no longer held their first)\n",
               t.windows_scored - t.windows_timed_by_middle);
  }
  if (o.picture) {
    const std::vector<viz::Image> tiles = tally.sheet_tiles();
    if (tiles.empty()) {
      fmt::print("  pictures   none: no window was processed\n");
    } else {
      const fs::path png = out_dir / "detections.png";
      viz::write_png(demo::contact_sheet(tiles, 4), png);
      fmt::print("  pictures   {} ({} windows: detections green with score, truth grey)\n", png.string(), tiles.size());
      fmt::print("             {} ({} frames, MJPG at {} fps, one per {} ms of the stream)\n", tally_options.video.string(),
                 tally.video_frames(), tally_options.video_fps, 1000.0 / tally_options.video_fps);
    }
  }
  std::fflush(stdout);
}

}  // namespace evrace::tools
