#pragma once
// One window through the network: the histogram's active sites in the model's plane (pad or
// nearest resize), forward (the GRU state carried unless the window starts a sequence), YOLO
// decode, and the boxes mapped to SENSOR pixels and clipped to the sensor.

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "evrace/detector/detector_model.hpp"
#include "evrace/detector/window_assembler.hpp"
#include "evrace/events/histogram.hpp"
#include "evrace/nn/yolo.hpp"

namespace evrace::detector {

// A detection in sensor pixels: top-left corner (x = column, y = row), size, score in (0, 1).
struct SensorDetection {
  float x = 0;
  float y = 0;
  float w = 0;
  float h = 0;
  float score = 0;
  uint32_t class_id = 0;  // 0 = gate
  float class_logit = 0;  // the cell's raw class logit (the reference's ranking, evrace eval)
};

struct WindowResult {
  uint64_t index = 0;
  int64_t first_t_ns = 0;  // sensor time of the window's first and last event
  int64_t last_t_ns = 0;
  int64_t stamp_ns = 0;    // the last event's time in the caller's clock
  size_t events = 0;
  size_t active_sites = 0;      // pixels of the plane with a count (the network's input sites)
  uint64_t skipped_events = 0;  // events outside the sensor resolution
  bool state_reset = false;     // the recurrent state was zeroed before this window
  bool ran = false;             // false: no active site, the network was not run
  events::Resolution sensor;
  std::vector<SensorDetection> detections;  // by decreasing score
  std::vector<float> outputs;  // the raw network outputs (grid cells x 11); empty if not ran
};

// Throws std::invalid_argument naming both sizes when the sensor cannot be placed in the model's
// plane in this mode (Pad: a sensor larger than the plane).
events::PlaneMapping make_plane_mapping(events::Resolution sensor, events::PlaneMapping::Mode mode,
                                        const nn::ModelConfig& model);

// Plane boxes -> sensor pixels, clipped to [0, width] x [0, height]; boxes with nothing left
// are dropped. Order is kept.
std::vector<SensorDetection> to_sensor(const std::vector<nn::Detection>& plane,
                                       const events::PlaneMapping& mapping);

class WindowInference {
 public:
  // model must outlive this object.
  WindowInference(DetectorModel& model, events::PlaneMapping::Mode mode, nn::DecodeOptions decode);

  // Runs one window. A window of another sensor resolution than the previous one rebuilds the
  // mapping and resets the state. Throws std::invalid_argument if the sensor does not fit.
  WindowResult run(const WindowJob& job);
  void reset_state() { model_.reset_state(); }
  const nn::DecodeOptions& decode_options() const { return decode_; }
  DetectorModel& model() { return model_; }

 private:
  DetectorModel& model_;
  events::PlaneMapping::Mode mode_;
  nn::DecodeOptions decode_;
  nn::YoloGeometry geometry_;
  std::optional<events::PlaneMapping> mapping_;
  events::SparseInput input_;  // reused buffers
};

}  // namespace evrace::detector
