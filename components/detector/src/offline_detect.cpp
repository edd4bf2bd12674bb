#include "evrace/detector/offline_detect.hpp"

#include <fmt/core.h>

#include <chrono>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "evrace/events/files.hpp"

namespace evrace::detector {

OfflineRun run_offline(DetectorModel& model, const DetectorConfig& given, double confidence_threshold,
                       const OfflineOptions& options) {
  const DetectorConfig config = resolve_config(given, model);
  const auto start = std::chrono::steady_clock::now();
  std::unique_ptr<events::EventReader> reader = events::open_reader(options.recording);
  events::Resolution sensor = reader->info().resolution;
  if (!sensor.known()) sensor = options.sensor;
  if (!sensor.known()) {
    throw std::invalid_argument(fmt::format(
        "{}: the file does not declare its sensor size; pass it (--sensor-width, --sensor-height)",
        options.recording.string()));
  }
  try {
    check_sensor(model.contract(), sensor, model.source());
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format("{}: {}", options.recording.string(), e.what()));
  }
  try {
    (void)make_plane_mapping(sensor, config.mapping_mode(), model.config());
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(fmt::format("{}: {} (model {})", options.recording.string(), e.what(), model.source()));
  }

  OfflineRun run;
  OfflineSummary& s = run.summary;
  s.recording = options.recording.string();
  s.model = model.source();
  s.architecture = model.architecture();
  s.plane_mode = config.plane_mode;
  s.confidence_threshold = confidence_threshold;
  s.nms_iou = config.nms_iou;
  s.threads = model.threads();
  s.sensor = sensor;

  model.reset_state();
  DetectionPipeline pipeline(model, config, confidence_threshold, options.reset_on_time_jump);
  std::vector<events::Event> chunk;
  const uint64_t file_bytes = reader->info().file_bytes;
  while (reader->read(chunk, options.read_chunk_events)) {
    s.events += chunk.size();
    for (WindowResult& r : pipeline.push(chunk, sensor)) run.windows.push_back(std::move(r));
    if (options.progress) options.progress(reader->bytes_read(), file_bytes);
  }
  s.trailing_events = pipeline.finish();
  for (const WindowResult& r : run.windows) {
    s.detections += r.detections.size();
    if (!r.detections.empty()) ++s.windows_with_detections;
    s.skipped_events += r.skipped_events;
    if (r.state_reset && r.index > 0) ++s.sequence_resets;
  }
  s.windows = run.windows.size();
  s.time_jumps = pipeline.counters().time_jumps;
  s.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return run;
}

std::vector<events::Box> to_boxes(const std::vector<WindowResult>& windows) {
  std::vector<events::Box> boxes;
  for (const WindowResult& r : windows) {
    for (const SensorDetection& d : r.detections) {
      events::Box b;
      b.t_us = static_cast<uint64_t>(r.last_t_ns / 1000);
      b.x = d.x;
      b.y = d.y;
      b.w = d.w;
      b.h = d.h;
      b.class_id = d.class_id;
      b.confidence = d.score;
      b.track_id = 0;
      boxes.push_back(b);
    }
  }
  return boxes;
}

std::string to_json(const OfflineRun& run) {
  const OfflineSummary& s = run.summary;
  nlohmann::json windows = nlohmann::json::array();
  for (const WindowResult& r : run.windows) {
    nlohmann::json dets = nlohmann::json::array();
    for (const SensorDetection& d : r.detections) {
      dets.push_back({{"x", d.x}, {"y", d.y}, {"w", d.w}, {"h", d.h}, {"score", d.score},
                      {"class_id", d.class_id}});
    }
    windows.push_back({{"index", r.index},
                       {"t_first_us", r.first_t_ns / 1000},
                       {"t_us", r.last_t_ns / 1000},
                       {"events", r.events},
                       {"active_sites", r.active_sites},
                       {"state_reset", r.state_reset},
                       {"detections", std::move(dets)}});
  }
  nlohmann::json summary = {
      {"recording", s.recording},
      {"model", s.model},
      {"architecture", s.architecture},
      {"plane_mode", s.plane_mode},
      {"confidence_threshold", s.confidence_threshold},
      {"nms_iou", s.nms_iou},
      {"threads", s.threads},
      {"sensor_width", s.sensor.width},
      {"sensor_height", s.sensor.height},
      {"events", s.events},
      {"windows", s.windows},
      {"windows_with_detections", s.windows_with_detections},
      {"detections", s.detections},
      {"trailing_events_dropped", s.trailing_events},
      {"time_jumps", s.time_jumps},
      {"sequence_resets", s.sequence_resets},
      {"skipped_events", s.skipped_events}};
  nlohmann::json doc = {{"summary", std::move(summary)}, {"windows", std::move(windows)}};
  return doc.dump(1);
}

void write_offline_outputs(const OfflineRun& run, const std::filesystem::path& npy,
                           const std::filesystem::path& json) {
  events::write_boxes(npy, to_boxes(run.windows));
  std::ofstream out(json, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error(fmt::format("{}: cannot write the JSON report", json.string()));
  out << to_json(run) << '\n';
  if (!out.flush()) throw std::runtime_error(fmt::format("{}: write failed", json.string()));
}

}  // namespace evrace::detector
