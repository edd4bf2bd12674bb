#pragma once
// The labelled windows of one recording (SPEC.md sections 1 and 5): 10,000 consecutive events per
// window, no overlap, the trailing partial window dropped; labels = the truth at the window's
// middle time (events::window_truth: each track interpolated between the ticks around it by
// default), at most 15, mapped to network-plane pixels by the same PlaneMapping as the input.

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "evrace/events/boxes.hpp"
#include "evrace/events/event.hpp"
#include "evrace/events/files.hpp"
#include "evrace/events/histogram.hpp"
#include "evrace/events/window.hpp"
#include "evrace/events/window_truth.hpp"
#include "evrace/nn/yolo.hpp"
#include "evrace/train/dataset.hpp"

namespace evrace::train {

struct WindowOptions {
  size_t window_events = events::kDefaultWindowEvents;
  events::PlaneMapping::Mode mapping = events::PlaneMapping::Mode::Pad;
  size_t max_labels = 15;
  events::LabelPolicy labels = events::LabelPolicy::Interpolate;
};

struct LabeledWindow {
  std::vector<events::Event> events;
  std::vector<nn::Box> labels;       // network-plane pixels
  std::vector<events::Box> truth;    // the same boxes in sensor pixels
  int64_t first_t_us = 0;
  int64_t last_t_us = 0;
  uint64_t index = 0;           // window number inside its recording
};

// Sensor boxes -> network-plane boxes (nn::Box is row, col, height, width).
std::vector<nn::Box> to_plane(std::span<const events::Box> truth, const events::PlaneMapping& mapping);

// Full windows a recording holds: from the file size for .dat (8-byte records after the header),
// else by reading it through.
uint64_t count_windows(const Recording& recording, size_t window_events);

// Streams the windows of one recording in order. Throws events::FormatError / std::runtime_error
// naming the file on a corrupt or unreadable events or boxes file.
class RecordingWindowReader {
 public:
  RecordingWindowReader(const Recording& recording, const WindowOptions& options);

  // The next full window; false at the end (the trailing partial window is dropped).
  bool next(LabeledWindow& out);
  // Skips n windows (resuming a lane); false if the recording ends first.
  bool skip(uint64_t n);
  uint64_t windows_read() const { return windows_read_; }
  const events::PlaneMapping& mapping() const { return mapping_; }
  const Recording& recording() const { return recording_; }
  const events::LabelRule& label_rule() const { return rule_; }

 private:
  bool fill();  // ensures window_events buffered events; false at the end

  Recording recording_;
  WindowOptions options_;
  std::unique_ptr<events::EventReader> reader_;
  events::PlaneMapping mapping_;
  std::vector<events::Box> boxes_;  // sorted by time
  events::LabelRule rule_;
  std::vector<events::Event> buffer_;
  size_t buffer_pos_ = 0;
  std::vector<events::Event> chunk_;
  uint64_t windows_read_ = 0;
};

}  // namespace evrace::train
