#pragma once
// The labelled windows of one recording (SPEC.md sections 1 and 5): 10,000 consecutive events per
// window, no overlap, the trailing partial window dropped; labels = the truth boxes whose time
// falls in [first event t, last event t] of the window and that are nearest the window's middle
// time (all boxes of that label tick), at most 15, mapped to network-plane pixels by the same
// PlaneMapping as the input.

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "evrace/events/boxes.hpp"
#include "evrace/events/event.hpp"
#include "evrace/events/files.hpp"
#include "evrace/events/histogram.hpp"
#include "evrace/nn/yolo.hpp"
#include "evrace/train/dataset.hpp"

namespace evrace::train {

struct WindowOptions {
  size_t window_events = 10'000;
  events::PlaneMapping::Mode mapping = events::PlaneMapping::Mode::Pad;
  size_t max_labels = 15;
};

struct LabeledWindow {
  std::vector<events::Event> events;
  std::vector<nn::Box> labels;  // network-plane pixels
  int64_t first_t_us = 0;
  int64_t last_t_us = 0;
  uint64_t index = 0;           // window number inside its recording
};

// The label rule above. `boxes` sorted by t_us (stable). The middle is (first + last) / 2; when two
// label ticks are equally near it, the earlier one is taken.
std::vector<nn::Box> window_labels(std::span<const events::Box> boxes, int64_t first_t_us, int64_t last_t_us,
                                   const events::PlaneMapping& mapping, size_t max_labels);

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

 private:
  bool fill();  // ensures window_events buffered events; false at the end

  Recording recording_;
  WindowOptions options_;
  std::unique_ptr<events::EventReader> reader_;
  events::PlaneMapping mapping_;
  std::vector<events::Box> boxes_;  // sorted by time
  std::vector<events::Event> buffer_;
  size_t buffer_pos_ = 0;
  std::vector<events::Event> chunk_;
  uint64_t windows_read_ = 0;
};

}  // namespace evrace::train
