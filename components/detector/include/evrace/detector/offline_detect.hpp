#pragma once
// `evrace detect RECORDING`: the detection pipeline over a recording file (.dat, .raw EVT 2.0/3.0,
// .txt), in order, the recurrent state carried from the first window to the last (a time jump
// with reset_on_time_jump, a pause longer than max_gap_ms resets it). Outputs: <stem>_bbox.npy in the N-AU-DR layout (ts = the
// window's last event time in us, x y w h in sensor pixels, class_id 0, confidence = score,
// track_id 0) and a JSON report (per window: t, events, active sites, detections; a summary).

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "evrace/detector/detection_pipeline.hpp"
#include "evrace/events/boxes.hpp"

namespace evrace::detector {

struct OfflineOptions {
  std::filesystem::path recording;
  events::Resolution sensor;  // for files that declare none (.txt); ignored otherwise
  size_t read_chunk_events = 65'536;
  // false (default, the paper's evaluation): one sequence for the whole file, time jumps only
  // counted; true: a pause longer than max_gap_ms resets the state as in the live node.
  bool reset_on_time_jump = false;
  // Called after each read with (bytes read, file bytes), for a progress bar.
  std::function<void(uint64_t, uint64_t)> progress;
};

struct OfflineSummary {
  std::string recording;
  std::string model;
  std::string architecture;
  std::string plane_mode;
  double confidence_threshold = 0;
  double nms_iou = 0;
  int threads = 1;
  events::Resolution sensor;
  uint64_t events = 0;            // read from the file
  uint64_t windows = 0;
  uint64_t windows_with_detections = 0;
  uint64_t detections = 0;
  uint64_t trailing_events = 0;   // dropped: the last partial window
  uint64_t time_jumps = 0;        // pauses > max_gap_ms or time going backwards inside the file
  uint64_t sequence_resets = 0;   // state resets after the first window
  uint64_t skipped_events = 0;    // outside the sensor
  double seconds = 0;             // wall time of the run (not in the JSON: outputs stay reproducible)
  double ms_per_window() const { return windows > 0 ? 1e3 * seconds / static_cast<double>(windows) : 0; }
};

struct OfflineRun {
  std::vector<WindowResult> windows;
  OfflineSummary summary;
};

// Throws events::FormatError for an unreadable/corrupt recording, std::invalid_argument for a
// sensor that does not fit the model's plane or an unknown sensor size (naming the file).
OfflineRun run_offline(DetectorModel& model, const DetectorConfig& config, double confidence_threshold,
                       const OfflineOptions& options);

// One box per detection, in window order (N-AU-DR _bbox.npy records).
std::vector<events::Box> to_boxes(const std::vector<WindowResult>& windows);
// The JSON report (pretty-printed).
std::string to_json(const OfflineRun& run);
// Writes both; throws std::runtime_error / events::FormatError naming the file on failure.
void write_offline_outputs(const OfflineRun& run, const std::filesystem::path& npy,
                           const std::filesystem::path& json);

}  // namespace evrace::detector
