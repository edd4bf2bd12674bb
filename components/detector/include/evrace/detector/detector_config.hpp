#pragma once
// The detector's parameters (node name "detector"), loaded from params/detector.yaml with core's
// ParamFile. The defaults live here only; the table (detector_param_table) gives unit, range and
// description of each key.

#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "evrace/core/interfaces.hpp"
#include "evrace/events/histogram.hpp"
#include "evrace/events/window.hpp"
#include "evrace/nn/yolo.hpp"

namespace evrace::core {
class ParamFile;
template <typename Config>
class ParamTable;
}

namespace evrace::detector {

struct DetectorConfig {
  std::string model = "models/gate_detector.evnn";  // resolved by resolve_model_path()
  unsigned long window_events = events::kDefaultWindowEvents;  // events per window (no overlap)
  // "pad": sensor centred in the network plane without resampling (default);
  // "resize": the reference's nearest-neighbour stretch.
  std::string plane_mode = "pad";
  double confidence_threshold = nn::kDefaultLiveConfidenceThreshold;  // live participant (the robot)
  double offline_confidence_threshold = nn::kDefaultConfidenceThreshold;  // `evrace detect RECORDING`
  double nms_iou = nn::kDefaultNmsIou;
  int threads = 1;            // inference threads (results are bit-identical for any count)
  double max_gap_ms = 100.0;  // a pause longer than this between events resets the GRU state
  bool reset_on_drop = false;  // live: true = a dropped (skipped) window resets the state like a seq gap
  // live: "latest" (drop windows while inference is busy) or "lossless" (the subscription waits:
  // bag replays through the live node, playback tests).
  std::string window_queue = "latest";
  std::string input_topic{core::topics::kEvents};
  std::string output_topic{core::topics::kDetections};
  double diagnostics_period_s = 1.0;
  // The keys the params file or an override set. window_events, plane_mode and the thresholds
  // come from the model file (apply_model_contract) unless set here.
  std::set<std::string> explicit_keys;
  bool is_explicit(const std::string& key) const { return explicit_keys.count(key) > 0; }

  events::PlaneMapping::Mode mapping_mode() const {
    return plane_mode == "resize" ? events::PlaneMapping::Mode::NearestResize
                                  : events::PlaneMapping::Mode::Pad;
  }
  long long max_gap_ns() const { return static_cast<long long>(max_gap_ms * 1e6); }
};

// Every detector key with unit, range and description: what the loader checks, and the source of
// params/detector.yaml and the README's table (`evrace params detector`).
const core::ParamTable<DetectorConfig>& detector_param_table();

// Reads every detector key, checks types and ranges, then finish() (unknown keys are errors).
// Throws core::ParamError naming the source, the key and the value.
DetectorConfig load_detector_config(core::ParamFile& file);
// path may be empty (defaults only); overrides are "key:=value" (ROS -p syntax).
DetectorConfig load_detector_config(const std::string& path,
                                    const std::vector<std::string>& overrides);

// A relative model path is tried under the working directory, then under the source tree
// (EVRACE_SOURCE_DIR; the shipped model lives there as models/gate_detector.evnn). Throws
// std::runtime_error when neither exists; for the default model the message says where the
// shipped one belongs and how to pass another (--model) or use --random-init.
std::filesystem::path resolve_model_path(const std::string& model);
// The same with the source tree given (tests; a moved or installed binary).
std::filesystem::path resolve_model_path(const std::string& model, const std::filesystem::path& source_dir);

}  // namespace evrace::detector
