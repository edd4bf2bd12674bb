// Dense two-channel count histogram.

#include <algorithm>

#include "evrace/events/histogram.hpp"

namespace evrace::events {

Histogram::Histogram(uint32_t height, uint32_t width)
    : height_(height), width_(width), counts_(size_t{2} * height * width, 0.0F) {}

void Histogram::clear() {
  std::fill(counts_.begin(), counts_.end(), 0.0F);
  skipped_ = 0;
}

void Histogram::add(std::span<const Event> events) {
  for (const Event& e : events) {
    if (e.x >= width_ || e.y >= height_) {
      ++skipped_;
      continue;
    }
    at(e.p != 0 ? 1 : 0, e.y, e.x) += 1.0F;
  }
}

}  // namespace evrace::events
