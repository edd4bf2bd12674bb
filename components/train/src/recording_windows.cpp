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

std::vector<nn::Box> window_labels(std::span<const ev::Box> boxes, int64_t first_t_us, int64_t last_t_us,
                                   const ev::PlaneMapping& mapping, size_t max_labels) {
  std::vector<nn::Box> out;
  if (last_t_us < first_t_us || first_t_us < 0) return out;
  const uint64_t lo = static_cast<uint64_t>(first_t_us);
  const uint64_t hi = static_cast<uint64_t>(last_t_us);
  auto begin = std::lower_bound(boxes.begin(), boxes.end(), lo, [](const ev::Box& b, uint64_t t) { return b.t_us < t; });
  auto end = std::upper_bound(begin, boxes.end(), hi, [](uint64_t t, const ev::Box& b) { return t < b.t_us; });
  if (begin == end) return out;
  // Twice the distance to the middle, in integers: |2 t - (first + last)|.
  const int64_t mid2 = first_t_us + last_t_us;
  uint64_t best_t = begin->t_us;
  int64_t best_d = INT64_MAX;
  for (auto it = begin; it != end; ++it) {
    const int64_t d = std::abs(2 * static_cast<int64_t>(it->t_us) - mid2);
    if (d < best_d) {
      best_d = d;
      best_t = it->t_us;
    }
  }
  for (auto it = begin; it != end && out.size() < max_labels; ++it) {
    if (it->t_us != best_t) continue;
    const ev::PixelBox p = mapping.sensor_to_plane({it->x, it->y, it->w, it->h});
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
  out.labels = window_labels(boxes_, out.first_t_us, out.last_t_us, mapping_, options_.max_labels);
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
