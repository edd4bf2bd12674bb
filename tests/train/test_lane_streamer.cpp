// Lanes of recordings played back to back (lane_streamer.hpp).
#include <gtest/gtest.h>

#include <set>

#include "evrace/train/lane_streamer.hpp"
#include "synthetic_dataset.hpp"

namespace evrace::train {
namespace {

namespace fs = std::filesystem;

struct LaneFixture : ::testing::Test {
  static void SetUpTestSuite() {
    dir = new fs::path(testing::fresh_temp_dir("lanes"));
    testing::SyntheticOptions o;
    o.duration_us = 30'000;  // 6,000 events: 3 windows of 2,000
    testing::write_synthetic_dataset(*dir, 5, 0, 0, o);
  }
  static void TearDownTestSuite() { delete dir; }
  static WindowOptions windows() {
    WindowOptions w;
    w.window_events = 2'000;
    return w;
  }
  static fs::path* dir;
};
fs::path* LaneFixture::dir = nullptr;

std::vector<std::pair<size_t, uint64_t>> trace(LaneStreamer& s, int steps) {
  std::vector<std::pair<size_t, uint64_t>> out;
  LaneBatch b;
  for (int i = 0; i < steps; ++i) {
    s.next(b);
    for (size_t l = 0; l < b.windows.size(); ++l) out.emplace_back(b.recordings[l], b.windows[l].index);
  }
  return out;
}

TEST_F(LaneFixture, GivenTheSameSeed_WhenStreamed_ThenTheSameRecordingsAndWindowsComeInTheSameOrder) {
  LaneStreamer a(scan_recordings(*dir / "train"), 3, 7, windows());
  LaneStreamer b(scan_recordings(*dir / "train"), 3, 7, windows());
  EXPECT_EQ(trace(a, 12), trace(b, 12));
  LaneStreamer c(scan_recordings(*dir / "train"), 3, 8, windows());
  EXPECT_NE(trace(c, 12), trace(a, 12));
  EXPECT_EQ(a.total_windows(), 15u);
}

TEST_F(LaneFixture, GivenLanes_WhenStreamed_ThenEachRecordingStartIsFlaggedAndLanesHoldDifferentRecordings) {
  LaneStreamer s(scan_recordings(*dir / "train"), 3, 1, windows());
  LaneBatch b;
  for (int step = 0; step < 9; ++step) {
    s.next(b);
    // The first three recordings of one epoch's permutation (later ones may meet the next epoch's).
    std::set<size_t> distinct(b.recordings.begin(), b.recordings.end());
    if (step < 3) {
      EXPECT_EQ(distinct.size(), 3u);
    }
    for (size_t l = 0; l < 3; ++l) {
      EXPECT_EQ(b.starts[l], b.windows[l].index == 0);
      EXPECT_EQ(b.windows[l].index, static_cast<uint64_t>(step % 3));  // 3 windows per recording
    }
  }
}

TEST_F(LaneFixture, GivenSavedPositions_WhenRestoredInANewStreamer_ThenItContinuesIdentically) {
  LaneStreamer a(scan_recordings(*dir / "train"), 4, 3, windows());
  trace(a, 5);
  const auto positions = a.positions();
  LaneStreamer b(scan_recordings(*dir / "train"), 4, 3, windows());
  b.restore(positions);
  EXPECT_EQ(trace(a, 7), trace(b, 7));
  EXPECT_THROW(b.restore({}), std::invalid_argument);
}

TEST(LaneStreamer, GivenRecordingsShorterThanOneWindow_WhenConstructed_ThenThrows) {
  const fs::path dir = testing::fresh_temp_dir("lanes_short");
  testing::SyntheticOptions o;
  o.duration_us = 5'000;  // 1,000 events
  testing::write_synthetic_recording(dir, "short", o);
  EXPECT_THROW(LaneStreamer(scan_recordings(dir), 2, 1, {}), std::invalid_argument);
}

}  // namespace
}  // namespace evrace::train
