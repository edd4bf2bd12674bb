// Sensor -> network plane placement (pad or nearest-neighbour stretch) and the box transforms.

#include <fmt/format.h>

#include <stdexcept>

#include "evrace/events/histogram.hpp"

namespace evrace::events {

PlaneMapping::PlaneMapping(Resolution sensor, Mode mode, uint32_t plane_rows, uint32_t plane_cols)
    : sensor_(sensor), mode_(mode), plane_rows_(plane_rows), plane_cols_(plane_cols) {
  if (!sensor.known() || plane_rows == 0 || plane_cols == 0) {
    throw std::invalid_argument(fmt::format(
        "PlaneMapping: sensor {}x{} and plane {}x{} (rows x cols) must all be non-zero",
        sensor.height, sensor.width, plane_rows, plane_cols));
  }
  if (mode == Mode::Pad) {
    if (sensor.height > plane_rows || sensor.width > plane_cols) {
      throw std::invalid_argument(fmt::format(
          "PlaneMapping: sensor {}x{} (rows x cols) does not fit the {}x{} plane without "
          "resampling; use NearestResize", sensor.height, sensor.width, plane_rows, plane_cols));
    }
    row_offset_ = (plane_rows - sensor.height) / 2;
    col_offset_ = (plane_cols - sensor.width) / 2;
  }
  build_axis(sensor.height, plane_rows, row_offset_, row_first_, row_count_);
  build_axis(sensor.width, plane_cols, col_offset_, col_first_, col_count_);
}

void PlaneMapping::build_axis(uint32_t sensor_size, uint32_t plane_size, uint32_t offset,
                              std::vector<uint32_t>& first, std::vector<uint32_t>& count) const {
  first.assign(sensor_size, 0);
  count.assign(sensor_size, 0);
  if (mode_ == Mode::Pad) {
    for (uint32_t s = 0; s < sensor_size; ++s) {
      first[s] = offset + s;
      count[s] = 1;
    }
    return;
  }
  // Walk the plane and apply the resize rule src = floor(dst * src_size / dst_size) exactly;
  // the plane pixels showing one sensor pixel are contiguous.
  for (uint32_t d = 0; d < plane_size; ++d) {
    const auto s = static_cast<uint32_t>(uint64_t{d} * sensor_size / plane_size);
    if (count[s] == 0) first[s] = d;
    ++count[s];
  }
}

PixelBox PlaneMapping::sensor_to_plane(const PixelBox& box) const {
  if (mode_ == Mode::Pad) {
    return {box.x + static_cast<float>(col_offset_), box.y + static_cast<float>(row_offset_),
            box.w, box.h};
  }
  const float sx = static_cast<float>(plane_cols_) / static_cast<float>(sensor_.width);
  const float sy = static_cast<float>(plane_rows_) / static_cast<float>(sensor_.height);
  return {box.x * sx, box.y * sy, box.w * sx, box.h * sy};
}

PixelBox PlaneMapping::plane_to_sensor(const PixelBox& box) const {
  if (mode_ == Mode::Pad) {
    return {box.x - static_cast<float>(col_offset_), box.y - static_cast<float>(row_offset_),
            box.w, box.h};
  }
  const float sx = static_cast<float>(sensor_.width) / static_cast<float>(plane_cols_);
  const float sy = static_cast<float>(sensor_.height) / static_cast<float>(plane_rows_);
  return {box.x * sx, box.y * sy, box.w * sx, box.h * sy};
}

Histogram PlaneMapping::histogram(std::span<const Event> events) const {
  Histogram h(plane_rows_, plane_cols_);
  uint64_t skipped = 0;
  for (const Event& e : events) {
    if (!sensor_.contains(e)) {
      ++skipped;
      continue;
    }
    const uint32_t channel = e.p != 0 ? 1 : 0;
    const uint32_t r0 = row_first_[e.y];
    const uint32_t c0 = col_first_[e.x];
    for (uint32_t r = r0; r < r0 + row_count_[e.y]; ++r) {
      for (uint32_t c = c0; c < c0 + col_count_[e.x]; ++c) h.at(channel, r, c) += 1.0F;
    }
  }
  h.add_skipped(skipped);
  return h;
}

}  // namespace evrace::events
