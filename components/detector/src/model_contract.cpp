#include "evrace/detector/model_contract.hpp"

#include "evrace/detector/detector_config.hpp"

#include <fmt/core.h>

#include <charconv>
#include <cmath>
#include <stdexcept>

namespace evrace::detector {

namespace {

constexpr const char* kWindowEvents = "window_events";
constexpr const char* kPlaneMapping = "plane_mapping";
constexpr const char* kSensorWidth = "sensor_width";
constexpr const char* kSensorHeight = "sensor_height";
constexpr const char* kConfidence = "confidence_threshold";
constexpr const char* kLiveConfidence = "live_confidence_threshold";
constexpr const char* kNms = "nms_iou";
constexpr const char* kLabelPolicy = "label_policy";
constexpr const char* kRecipe = "recipe";
constexpr const char* kTrainingData = "training_data";

[[noreturn]] void bad(const std::string& source, const std::string& key, const std::string& value,
                      const std::string& want) {
  throw std::runtime_error(fmt::format("{}: metadata '{}' = '{}': {}", source, key, value, want));
}

uint64_t to_count(const std::string& source, const std::string& key, const std::string& value, uint64_t lo,
                  uint64_t hi) {
  uint64_t v = 0;
  const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), v);
  if (ec != std::errc() || end != value.data() + value.size() || v < lo || v > hi) {
    bad(source, key, value, fmt::format("an integer in {}..{}", lo, hi));
  }
  return v;
}

double to_fraction(const std::string& source, const std::string& key, const std::string& value) {
  double v = 0;
  const auto [end, ec] = std::from_chars(value.data(), value.data() + value.size(), v);
  if (ec != std::errc() || end != value.data() + value.size() || !(v >= 0.0 && v <= 1.0)) {
    bad(source, key, value, "a number in 0..1");
  }
  return v;
}

std::string number(double v) { return fmt::format("{}", v); }

}  // namespace

std::string_view plane_mapping_name(events::PlaneMapping::Mode mode) {
  return mode == events::PlaneMapping::Mode::Pad ? "pad" : "resize";
}

std::optional<events::PlaneMapping::Mode> parse_plane_mapping(std::string_view name) {
  if (name == "pad") return events::PlaneMapping::Mode::Pad;
  if (name == "resize") return events::PlaneMapping::Mode::NearestResize;
  return std::nullopt;
}

ModelContract contract_from_metadata(const nn::ModelMetadata& metadata, uint32_t format_version,
                                     const std::string& source) {
  ModelContract c;
  if (format_version < 2) {
    c.label_policy = events::LabelPolicy::Inside;  // every model before the metadata
    return c;
  }
  if (metadata.empty()) return c;  // saved without a contract (tests, intermediate copies)
  c.from_file = true;
  for (const auto& [key, value] : metadata) {
    if (key == kWindowEvents) {
      c.window_events = to_count(source, key, value, 1, 100'000'000);
    } else if (key == kPlaneMapping) {
      const auto m = parse_plane_mapping(value);
      if (!m) bad(source, key, value, "pad or resize");
      c.plane_mapping = *m;
    } else if (key == kSensorWidth) {
      c.sensor.width = static_cast<uint32_t>(to_count(source, key, value, 0, 65'535));
    } else if (key == kSensorHeight) {
      c.sensor.height = static_cast<uint32_t>(to_count(source, key, value, 0, 65'535));
    } else if (key == kConfidence) {
      c.confidence_threshold = to_fraction(source, key, value);
    } else if (key == kLiveConfidence) {
      c.live_confidence_threshold = to_fraction(source, key, value);
    } else if (key == kNms) {
      c.nms_iou = to_fraction(source, key, value);
    } else if (key == kLabelPolicy) {
      const auto p = events::parse_label_policy(value);
      if (!p) bad(source, key, value, "interpolate, nearest or inside");
      c.label_policy = *p;
    } else if (key == kRecipe) {
      c.recipe = value;
    } else if (key == kTrainingData) {
      c.training_data = value;
    } else {
      throw std::runtime_error(fmt::format("{}: unknown metadata key '{}' (value '{}')", source, key, value));
    }
  }
  return c;
}

nn::ModelMetadata to_metadata(const ModelContract& c) {
  nn::ModelMetadata m{{kWindowEvents, std::to_string(c.window_events)},
                      {kPlaneMapping, std::string(plane_mapping_name(c.plane_mapping))},
                      {kConfidence, number(c.confidence_threshold)},
                      {kLiveConfidence, number(c.live_confidence_threshold)},
                      {kNms, number(c.nms_iou)},
                      {kLabelPolicy, std::string(events::label_policy_name(c.label_policy))}};
  if (c.sensor.known()) {
    m[kSensorWidth] = std::to_string(c.sensor.width);
    m[kSensorHeight] = std::to_string(c.sensor.height);
  }
  if (!c.recipe.empty()) m[kRecipe] = c.recipe;
  if (!c.training_data.empty()) m[kTrainingData] = c.training_data;
  return m;
}

void check_window_events(const ModelContract& contract, uint64_t window_events, const std::string& source) {
  if (window_events != contract.window_events) {
    throw std::invalid_argument(fmt::format(
        "{}: the model takes windows of {} events, asked for {} (leave window_events unset to use the model's)",
        source, contract.window_events, window_events));
  }
}

void check_plane_mapping(const ModelContract& contract, events::PlaneMapping::Mode mode, const std::string& source) {
  if (mode != contract.plane_mapping) {
    throw std::invalid_argument(fmt::format(
        "{}: the model was trained with plane mapping '{}', asked for '{}' (leave plane_mode unset to use the model's)",
        source, plane_mapping_name(contract.plane_mapping), plane_mapping_name(mode)));
  }
}

void check_sensor(const ModelContract& contract, events::Resolution sensor, const std::string& source) {
  if (contract.sensor.known() && !(sensor == contract.sensor)) {
    throw std::invalid_argument(fmt::format("{}: the model was trained for a {}x{} sensor, the events come from {}x{}",
                                            source, contract.sensor.width, contract.sensor.height, sensor.width,
                                            sensor.height));
  }
}

void apply_model_contract(DetectorConfig& config, const ModelContract& contract, const std::string& source) {
  if (!contract.from_file) return;
  if (config.is_explicit("window_events")) {
    check_window_events(contract, config.window_events, source);
  }
  config.window_events = static_cast<unsigned long>(contract.window_events);
  if (config.is_explicit("plane_mode")) check_plane_mapping(contract, config.mapping_mode(), source);
  config.plane_mode = std::string(plane_mapping_name(contract.plane_mapping));
  if (!config.is_explicit("confidence_threshold")) config.confidence_threshold = contract.live_confidence_threshold;
  if (!config.is_explicit("offline_confidence_threshold")) {
    config.offline_confidence_threshold = contract.confidence_threshold;
  }
  if (!config.is_explicit("nms_iou")) config.nms_iou = contract.nms_iou;
}

}  // namespace evrace::detector
