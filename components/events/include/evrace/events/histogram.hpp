#pragma once
// What the network sees of a window (SPEC.md section 1): a two-channel histogram of raw counts
// (channel 0 = OFF, channel 1 = ON, no normalisation, no clipping), placed into the network's
// 191 x 255 input plane, and the sparse list of active sites built from it.

#include <cstdint>
#include <span>
#include <vector>

#include "evrace/events/event.hpp"

namespace evrace::events {

inline constexpr uint32_t kPlaneRows = 191;
inline constexpr uint32_t kPlaneCols = 255;

// Dense 2 x height x width float counts, channel-major: index (c * height + row) * width + col.
class Histogram {
 public:
  Histogram(uint32_t height, uint32_t width);

  void clear();
  // Adds one count per event at (row y, col x, channel p); events outside are skipped and counted.
  void add(std::span<const Event> events);
  float at(uint32_t channel, uint32_t row, uint32_t col) const {
    return counts_[(static_cast<size_t>(channel) * height_ + row) * width_ + col];
  }
  float& at(uint32_t channel, uint32_t row, uint32_t col) {
    return counts_[(static_cast<size_t>(channel) * height_ + row) * width_ + col];
  }
  std::span<const float> data() const { return counts_; }
  uint32_t height() const { return height_; }
  uint32_t width() const { return width_; }
  uint64_t skipped() const { return skipped_; }  // events outside height x width since clear()
  void add_skipped(uint64_t n) { skipped_ += n; }  // for builders that filter events themselves

 private:
  uint32_t height_;
  uint32_t width_;
  std::vector<float> counts_;
  uint64_t skipped_ = 0;
};

// A box in pixels: top-left corner (x = column, y = row), width, height.
struct PixelBox {
  float x = 0;
  float y = 0;
  float w = 0;
  float h = 0;
};

// How sensor pixels land in the network plane.
//  Pad (default): the sensor image is copied without resampling, centred in the plane
//    (offset = floor((plane - sensor) / 2) per axis, 5 rows and 7 columns for 180 x 240),
//    the rest is zero. Boxes shift by the offset.
//  NearestResize: the reference's stretch, plane pixel (r, c) shows sensor pixel
//    (floor(r * H / 191), floor(c * W / 255)) (OpenCV INTER_NEAREST's index rule in exact integer
//    arithmetic); the duplicated rows/columns duplicate their counts. Boxes scale by 191/H, 255/W.
class PlaneMapping {
 public:
  enum class Mode { Pad, NearestResize };

  // Throws std::invalid_argument naming the sizes when the sensor is unknown, or larger than
  // the plane in Pad mode.
  PlaneMapping(Resolution sensor, Mode mode = Mode::Pad, uint32_t plane_rows = kPlaneRows,
               uint32_t plane_cols = kPlaneCols);

  Mode mode() const { return mode_; }
  Resolution sensor() const { return sensor_; }
  uint32_t plane_rows() const { return plane_rows_; }
  uint32_t plane_cols() const { return plane_cols_; }
  uint32_t row_offset() const { return row_offset_; }  // Pad mode
  uint32_t col_offset() const { return col_offset_; }  // Pad mode

  // Plane rows [first, first + count) that show sensor row y (count is 1 or more when
  // stretching, exactly 1 in Pad mode); same for columns.
  uint32_t first_row(uint32_t y) const { return row_first_[y]; }
  uint32_t row_count(uint32_t y) const { return row_count_[y]; }
  uint32_t first_col(uint32_t x) const { return col_first_[x]; }
  uint32_t col_count(uint32_t x) const { return col_count_[x]; }

  PixelBox sensor_to_plane(const PixelBox& box) const;
  PixelBox plane_to_sensor(const PixelBox& box) const;

  // The window's histogram in plane coordinates (2 x plane_rows x plane_cols). Events outside
  // the sensor resolution are skipped (Histogram::skipped()).
  Histogram histogram(std::span<const Event> events) const;

 private:
  void build_axis(uint32_t sensor_size, uint32_t plane_size, uint32_t offset,
                  std::vector<uint32_t>& first, std::vector<uint32_t>& count) const;

  Resolution sensor_;
  Mode mode_;
  uint32_t plane_rows_;
  uint32_t plane_cols_;
  uint32_t row_offset_ = 0;
  uint32_t col_offset_ = 0;
  std::vector<uint32_t> row_first_, row_count_, col_first_, col_count_;
};

// Active sites of one or more windows in plane coordinates: the pixels where either channel is
// non-zero, each with features [off_count, on_count]. Sites are sorted by (batch, row, col).
struct SparseSite {
  int32_t batch = 0;
  int32_t row = 0;
  int32_t col = 0;
};

struct SparseInput {
  uint32_t rows = kPlaneRows;
  uint32_t cols = kPlaneCols;
  int32_t batch_size = 0;           // samples appended so far
  std::vector<SparseSite> sites;
  std::vector<float> features;      // 2 per site: [off_count, on_count]
  uint64_t skipped = 0;             // events outside the sensor resolution

  size_t size() const { return sites.size(); }
  float off(size_t site) const { return features[2 * site]; }
  float on(size_t site) const { return features[2 * site + 1]; }
};

// Appends one window as batch index input.batch_size (then increments it). Built from the
// events directly (sort of pixel keys, no dense pass); identical to scanning the plane
// histogram row-major.
void append_sparse_window(SparseInput& input, std::span<const Event> events,
                          const PlaneMapping& mapping);
SparseInput make_sparse_input(std::span<const Event> events, const PlaneMapping& mapping);

}  // namespace evrace::events
