#pragma once
// What a model file says its caller must do (the .evnn metadata, nn/model_file.hpp): the window
// size, the sensor-to-plane mapping and the sensor it was trained for, its thresholds, the label
// policy of its training data, and the recipe and data it came from. The detector, `evrace eval`,
// `bench detector` and the demo take these from the model; params may override the thresholds
// only explicitly, and a window size, mapping or sensor that differs from the model's is an error
// naming both values. A version-1 file (no metadata) gets the defaults (10,000 events, pad, the
// thresholds of nn/yolo.hpp) with the labels every model had before ("inside") and the sensor
// unknown (not checked).

#include <cstdint>
#include <optional>
#include <string>

#include "evrace/events/histogram.hpp"
#include "evrace/events/window.hpp"
#include "evrace/events/window_truth.hpp"
#include "evrace/nn/model_file.hpp"
#include "evrace/nn/yolo.hpp"

namespace evrace::detector {

struct DetectorConfig;

struct ModelContract {
  uint64_t window_events = events::kDefaultWindowEvents;
  events::PlaneMapping::Mode plane_mapping = events::PlaneMapping::Mode::Pad;
  events::Resolution sensor;                 // {0, 0}: not recorded, not checked
  double confidence_threshold = nn::kDefaultConfidenceThreshold;           // offline and evaluation
  double live_confidence_threshold = nn::kDefaultLiveConfidenceThreshold;  // the live participant
  double nms_iou = nn::kDefaultNmsIou;
  events::LabelPolicy label_policy = events::LabelPolicy::Interpolate;
  std::string recipe;         // the training recipe's name ("" unknown)
  std::string training_data;  // data sets and their datagen seeds ("" unknown)
  bool from_file = false;     // false: a version-1 file, a file saved without metadata, or a
                              // model built in memory (the defaults, nothing checked)
};

// Metadata keys and the parsing of their values; throws std::runtime_error naming `source`, the
// key and the bad value (or an unknown key).
ModelContract contract_from_metadata(const nn::ModelMetadata& metadata, uint32_t format_version,
                                     const std::string& source);
nn::ModelMetadata to_metadata(const ModelContract& contract);

std::string_view plane_mapping_name(events::PlaneMapping::Mode mode);  // "pad" | "resize"
std::optional<events::PlaneMapping::Mode> parse_plane_mapping(std::string_view name);

// Throws std::invalid_argument naming both values when the caller's window size or mapping
// differs from the model's (`source` names the model file).
void check_window_events(const ModelContract& contract, uint64_t window_events, const std::string& source);
void check_plane_mapping(const ModelContract& contract, events::PlaneMapping::Mode mode, const std::string& source);
// A sensor other than the recorded one (when one is recorded).
void check_sensor(const ModelContract& contract, events::Resolution sensor, const std::string& source);

// The detector's parameters against its model: window_events and plane_mode are the model's
// unless set explicitly (then they must equal the model's: std::invalid_argument naming both);
// the thresholds are the model's unless set explicitly (an explicit value wins). A model without
// metadata (contract.from_file false) changes nothing.
void apply_model_contract(DetectorConfig& config, const ModelContract& contract, const std::string& source);

}  // namespace evrace::detector
