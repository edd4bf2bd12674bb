// Histogram channel order and raw counts; plane mapping (pad, nearest resize) incl. boxes;
// sparse active sites equal to the dense plane's non-zero pixels in row-major order.

#include <gtest/gtest.h>

#include <random>
#include <stdexcept>

#include "evrace/events/histogram.hpp"

namespace evrace::events {
namespace {

std::vector<Event> random_events(uint32_t n, uint32_t width, uint32_t height, uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<Event> events;
  for (uint32_t i = 0; i < n; ++i) {
    // Clustered coordinates so that pixels repeat.
    events.push_back(Event{static_cast<int64_t>(i), static_cast<uint16_t>(rng() % width),
                           static_cast<uint16_t>(rng() % height), static_cast<uint8_t>(rng() % 2)});
  }
  return events;
}

TEST(Histogram, GivenOnAndOffEvents_WhenAdded_ThenChannelZeroIsOffOneIsOnWithRawCounts) {
  Histogram h(180, 240);
  const std::vector<Event> events = {{0, 5, 7, 0}, {1, 5, 7, 0}, {2, 5, 7, 1}, {3, 239, 179, 1},
                                     {4, 240, 0, 1}, {5, 0, 180, 0}};
  h.add(events);
  EXPECT_EQ(h.at(0, 7, 5), 2.0F);
  EXPECT_EQ(h.at(1, 7, 5), 1.0F);
  EXPECT_EQ(h.at(1, 179, 239), 1.0F);
  EXPECT_EQ(h.at(0, 179, 239), 0.0F);
  EXPECT_EQ(h.skipped(), 2U);
  // Layout: channel-major [2][H][W].
  EXPECT_EQ(h.data()[(1 * 180 + 7) * 240 + 5], 1.0F);
  double sum = 0;
  for (float v : h.data()) sum += v;
  EXPECT_EQ(sum, 4.0);
  h.clear();
  EXPECT_EQ(h.at(0, 7, 5), 0.0F);
  EXPECT_EQ(h.skipped(), 0U);
}

TEST(PlaneMapping, GivenDavisSensorPadMode_WhenMapped_ThenCentredWithoutResampling) {
  const PlaneMapping m({240, 180});
  EXPECT_EQ(m.mode(), PlaneMapping::Mode::Pad);
  EXPECT_EQ(m.row_offset(), 5U);
  EXPECT_EQ(m.col_offset(), 7U);
  const std::vector<Event> events = {{0, 0, 0, 1}, {1, 239, 179, 0}};
  const Histogram h = m.histogram(events);
  EXPECT_EQ(h.height(), 191U);
  EXPECT_EQ(h.width(), 255U);
  EXPECT_EQ(h.at(1, 5, 7), 1.0F);
  EXPECT_EQ(h.at(0, 184, 246), 1.0F);
  const PixelBox box{10.0F, 20.0F, 30.0F, 40.0F};
  const PixelBox in_plane = m.sensor_to_plane(box);
  EXPECT_FLOAT_EQ(in_plane.x, 17.0F);
  EXPECT_FLOAT_EQ(in_plane.y, 25.0F);
  EXPECT_FLOAT_EQ(in_plane.w, 30.0F);
  EXPECT_FLOAT_EQ(in_plane.h, 40.0F);
  const PixelBox back = m.plane_to_sensor(in_plane);
  EXPECT_FLOAT_EQ(back.x, box.x);
  EXPECT_FLOAT_EQ(back.y, box.y);
}

TEST(PlaneMapping, GivenSensorLargerThanPlane_WhenPadModeRequested_ThenThrowsNamingSizes) {
  try {
    PlaneMapping m({640, 480});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("480x640"), std::string::npos) << e.what();
  }
  EXPECT_NO_THROW(PlaneMapping({640, 480}, PlaneMapping::Mode::NearestResize));
  EXPECT_THROW(PlaneMapping({0, 0}), std::invalid_argument);
}

TEST(PlaneMapping, GivenNearestResize_WhenMapped_ThenEqualsOpenCvIndexRuleOnTheSensorHistogram) {
  const PlaneMapping m({240, 180}, PlaneMapping::Mode::NearestResize);
  // 11 of the 180 rows and 15 of the 240 columns are shown twice.
  uint32_t doubled_rows = 0, doubled_cols = 0, rows = 0, cols = 0;
  for (uint32_t y = 0; y < 180; ++y) {
    rows += m.row_count(y);
    doubled_rows += m.row_count(y) == 2 ? 1 : 0;
  }
  for (uint32_t x = 0; x < 240; ++x) {
    cols += m.col_count(x);
    doubled_cols += m.col_count(x) == 2 ? 1 : 0;
  }
  EXPECT_EQ(rows, 191U);
  EXPECT_EQ(cols, 255U);
  EXPECT_EQ(doubled_rows, 11U);
  EXPECT_EQ(doubled_cols, 15U);

  const auto events = random_events(20'000, 240, 180, 1);
  Histogram sensor(180, 240);
  sensor.add(events);
  const Histogram plane = m.histogram(events);
  for (uint32_t c = 0; c < 2; ++c) {
    for (uint32_t r = 0; r < 191; ++r) {
      for (uint32_t col = 0; col < 255; ++col) {
        ASSERT_EQ(plane.at(c, r, col), sensor.at(c, r * 180 / 191, col * 240 / 255))
            << c << " " << r << " " << col;
      }
    }
  }
}

TEST(PlaneMapping, GivenNearestResize_WhenBoxesMapped_ThenScaledAndInverse) {
  const PlaneMapping m({240, 180}, PlaneMapping::Mode::NearestResize);
  const PixelBox full{0.0F, 0.0F, 240.0F, 180.0F};
  const PixelBox p = m.sensor_to_plane(full);
  EXPECT_FLOAT_EQ(p.w, 255.0F);
  EXPECT_FLOAT_EQ(p.h, 191.0F);
  const PixelBox box{24.0F, 18.0F, 48.0F, 36.0F};
  const PixelBox q = m.sensor_to_plane(box);
  EXPECT_FLOAT_EQ(q.x, 25.5F);
  EXPECT_FLOAT_EQ(q.y, 18.0F * 191.0F / 180.0F);
  const PixelBox back = m.plane_to_sensor(q);
  EXPECT_NEAR(back.x, box.x, 1e-4);
  EXPECT_NEAR(back.h, box.h, 1e-4);
}

void expect_sparse_matches_dense(const PlaneMapping& m, const std::vector<Event>& events) {
  const SparseInput sparse = make_sparse_input(events, m);
  const Histogram dense = m.histogram(events);
  size_t k = 0;
  for (uint32_t r = 0; r < m.plane_rows(); ++r) {
    for (uint32_t c = 0; c < m.plane_cols(); ++c) {
      const float off = dense.at(0, r, c), on = dense.at(1, r, c);
      if (off == 0.0F && on == 0.0F) continue;
      ASSERT_LT(k, sparse.size());
      EXPECT_EQ(sparse.sites[k].batch, 0);
      ASSERT_EQ(sparse.sites[k].row, static_cast<int32_t>(r));
      ASSERT_EQ(sparse.sites[k].col, static_cast<int32_t>(c));
      ASSERT_EQ(sparse.off(k), off);
      ASSERT_EQ(sparse.on(k), on);
      ++k;
    }
  }
  EXPECT_EQ(k, sparse.size());
  EXPECT_EQ(sparse.features.size(), 2 * sparse.size());
}

TEST(SparseInput, GivenWindow_WhenBuiltFromEvents_ThenSitesAreTheDensePlaneNonZerosRowMajor) {
  const auto events = random_events(10'000, 240, 180, 2);
  expect_sparse_matches_dense(PlaneMapping({240, 180}), events);
  expect_sparse_matches_dense(PlaneMapping({240, 180}, PlaneMapping::Mode::NearestResize), events);
}

TEST(SparseInput, GivenTwoWindows_WhenAppended_ThenBatchIndexPerSiteAndOrderByBatch) {
  const PlaneMapping m({240, 180});
  SparseInput input;
  const std::vector<Event> a = {{0, 3, 2, 1}, {1, 1, 2, 0}, {2, 3, 2, 1}, {3, 250, 2, 1}};
  const std::vector<Event> b = {{0, 0, 0, 0}};
  append_sparse_window(input, a, m);
  append_sparse_window(input, b, m);
  EXPECT_EQ(input.batch_size, 2);
  ASSERT_EQ(input.size(), 3U);
  EXPECT_EQ(input.sites[0].batch, 0);
  EXPECT_EQ(input.sites[0].row, 7);  // y 2 + row offset 5
  EXPECT_EQ(input.sites[0].col, 8);  // x 1 + col offset 7
  EXPECT_EQ(input.off(0), 1.0F);
  EXPECT_EQ(input.on(0), 0.0F);
  EXPECT_EQ(input.sites[1].col, 10);
  EXPECT_EQ(input.on(1), 2.0F);
  EXPECT_EQ(input.sites[2].batch, 1);
  EXPECT_EQ(input.sites[2].row, 5);
  EXPECT_EQ(input.sites[2].col, 7);
  EXPECT_EQ(input.skipped, 1U);
}

}  // namespace
}  // namespace evrace::events
