// Active sites of a window straight from its events: one key per (plane pixel, channel) count,
// sorted, then run-length grouped. Row-major order falls out of the key layout.

#include <array>
#include <bit>

#include "evrace/events/histogram.hpp"

namespace evrace::events {
namespace {

// LSD radix sort with 11-bit digits: two passes cover the 17-bit keys of a 191 x 255 plane,
// about ten times faster than a comparison sort for a 10,000-event window.
void radix_sort(std::vector<uint32_t>& keys, uint32_t max_key) {
  constexpr uint32_t kDigitBits = 11;
  constexpr uint32_t kBuckets = 1U << kDigitBits;
  std::vector<uint32_t> scratch(keys.size());
  const auto bits = static_cast<uint32_t>(std::bit_width(max_key));
  for (uint32_t shift = 0; shift < bits; shift += kDigitBits) {
    std::array<uint32_t, kBuckets> offsets{};
    for (uint32_t k : keys) ++offsets[(k >> shift) & (kBuckets - 1)];
    uint32_t sum = 0;
    for (uint32_t& o : offsets) {
      const uint32_t count = o;
      o = sum;
      sum += count;
    }
    for (uint32_t k : keys) scratch[offsets[(k >> shift) & (kBuckets - 1)]++] = k;
    keys.swap(scratch);
  }
}

}  // namespace

void append_sparse_window(SparseInput& input, std::span<const Event> events,
                          const PlaneMapping& mapping) {
  input.rows = mapping.plane_rows();
  input.cols = mapping.plane_cols();
  const Resolution sensor = mapping.sensor();
  const uint32_t cols = mapping.plane_cols();
  // key = (row * cols + col) * 2 + channel; fits 32 bits for any plane below 2^31 pixels.
  std::vector<uint32_t> keys;
  keys.reserve(events.size());
  for (const Event& e : events) {
    if (!sensor.contains(e)) {
      ++input.skipped;
      continue;
    }
    const uint32_t channel = e.p != 0 ? 1 : 0;
    const uint32_t r0 = mapping.first_row(e.y);
    const uint32_t c0 = mapping.first_col(e.x);
    const uint32_t r_end = r0 + mapping.row_count(e.y);
    const uint32_t c_end = c0 + mapping.col_count(e.x);
    for (uint32_t r = r0; r < r_end; ++r) {
      for (uint32_t c = c0; c < c_end; ++c) keys.push_back(((r * cols + c) << 1) | channel);
    }
  }
  radix_sort(keys, ((mapping.plane_rows() * cols) << 1) - 1);
  const int32_t batch = input.batch_size;
  input.sites.reserve(input.sites.size() + keys.size());
  input.features.reserve(input.features.size() + 2 * keys.size());
  size_t i = 0;
  while (i < keys.size()) {
    const uint32_t pixel = keys[i] >> 1;
    float counts[2] = {0.0F, 0.0F};
    for (; i < keys.size() && (keys[i] >> 1) == pixel; ++i) counts[keys[i] & 1U] += 1.0F;
    input.sites.push_back(SparseSite{batch, static_cast<int32_t>(pixel / cols),
                                     static_cast<int32_t>(pixel % cols)});
    input.features.push_back(counts[0]);
    input.features.push_back(counts[1]);
  }
  input.batch_size = batch + 1;
}

SparseInput make_sparse_input(std::span<const Event> events, const PlaneMapping& mapping) {
  SparseInput input;
  append_sparse_window(input, events, mapping);
  return input;
}

}  // namespace evrace::events
