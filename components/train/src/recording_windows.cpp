#include "evrace/train/recording_windows.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/core.h>

namespace evrace::train {

namespace ev = evrace::events;

namespace {

// The DAVIS240 of the paper's data set, for files whose header declares no resolution.
constexpr ev::Resolution kDefaultSensor{240, 180};

ev::Resolution sensor_of(const ev::EventReader& reader) {
  const ev::Resolution r = reader.info().resolution;
  return r.known() ? r : kDefaultSensor;
}

std::vector<ev::Box> sorted_boxes(const Recording& recording) {
  std::vector<ev::Box> boxes = ev::read_boxes(recording.boxes);
  std::stable_sort(boxes.begin(), boxes.end(), [](const ev::Box& a, const ev::Box& b) { return a.t_us < b.t_us; });
  return boxes;
}

}  // namespace

std::vector<nn::Box> to_plane(std::span<const ev::Box> truth, const ev::PlaneMapping& mapping) {
  std::vector<nn::Box> out;
  out.reserve(truth.size());
  for (const ev::Box& b : truth) {
    const ev::PixelBox p = mapping.sensor_to_plane({b.x, b.y, b.w, b.h});
    out.push_back({p.y, p.x, p.h, p.w});
  }
  return out;
}

uint64_t count_windows(const Recording& recording, size_t window_events) {
  auto reader = ev::open_reader(recording.events);
  const ev::RecordingInfo& info = reader->info();
  if (info.format == ev::FileFormat::Dat) {
    if (info.file_bytes < info.data_offset) return 0;
    // data_offset is the first 8-byte record; events the reader drops (out of range) make this
    // an upper bound, which is all the progress bar and the epoch length need.
    return (info.file_bytes - info.data_offset) / 8 / window_events;
  }
  std::vector<ev::Event> chunk;
  uint64_t events = 0;
  while (reader->read(chunk, 1 << 16)) events += chunk.size();
  return events / window_events;
}

RecordingWindowReader::RecordingWindowReader(const Recording& recording, const WindowOptions& options)
    : recording_(recording),
      options_(options),
      reader_(ev::open_reader(recording.events)),
      mapping_(sensor_of(*reader_), options.mapping),
      boxes_(sorted_boxes(recording)) {
  rule_.policy = options.labels;
  rule_.period_us = ev::label_period_us(boxes_);
  rule_.max_labels = options.max_labels;
  if (options.window_events == 0) throw std::invalid_argument("window_events must be at least 1");
}

bool RecordingWindowReader::fill() {
  while (buffer_.size() - buffer_pos_ < options_.window_events) {
    if (buffer_pos_ > 0) {
      buffer_.erase(buffer_.begin(), buffer_.begin() + static_cast<std::ptrdiff_t>(buffer_pos_));
      buffer_pos_ = 0;
    }
    if (!reader_->read(chunk_, std::max<size_t>(options_.window_events, 1 << 16))) return false;
    buffer_.insert(buffer_.end(), chunk_.begin(), chunk_.end());
  }
  return true;
}

bool RecordingWindowReader::next(LabeledWindow& out) {
  if (!fill()) return false;
  const auto first = buffer_.begin() + static_cast<std::ptrdiff_t>(buffer_pos_);
  out.events.assign(first, first + static_cast<std::ptrdiff_t>(options_.window_events));
  buffer_pos_ += options_.window_events;
  out.first_t_us = out.events.front().t_ns / 1000;
  out.last_t_us = out.events.back().t_ns / 1000;
  out.truth = ev::window_truth(boxes_, out.first_t_us, out.last_t_us, rule_);
  out.labels = to_plane(out.truth, mapping_);
  out.index = windows_read_++;
  return true;
}

bool RecordingWindowReader::skip(uint64_t n) {
  for (uint64_t i = 0; i < n; ++i) {
    if (!fill()) return false;
    buffer_pos_ += options_.window_events;
    ++windows_read_;
  }
  return true;
}

}  // namespace evrace::train
