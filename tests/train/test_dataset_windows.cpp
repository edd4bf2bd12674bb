// Data-set scanning, labelled windows and their label rule (dataset.hpp, recording_windows.hpp).
#include <gtest/gtest.h>

#include <fstream>

#include "evrace/events/boxes.hpp"
#include "evrace/events/files.hpp"
#include "evrace/train/dataset.hpp"
#include "evrace/train/recording_windows.hpp"
#include "synthetic_dataset.hpp"

namespace evrace::train {
namespace {

namespace ev = evrace::events;
namespace fs = std::filesystem;

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(LightLevel, GivenPaperFileNames_WhenParsed_ThenTheLevelBeforeLightIsReturned) {
  EXPECT_EQ(light_level_of("12-01-2021_10-00-00_1610445600_50light_gatemoved_td.dat"), "50");
  EXPECT_EQ(light_level_of("x_100light_td.dat"), "100");
  EXPECT_EQ(light_level_of("x_variedlight_td.dat"), "varied");
  EXPECT_EQ(light_level_of("01-02-2021_10-00-00_1612173600_0.3_td.dat"), "");
  EXPECT_EQ(light_group("100"), "100%");
  EXPECT_EQ(light_group("50"), "50%");
  EXPECT_EQ(light_group(""), "varied/other");
}

TEST(ScanRecordings, GivenAFolderWithoutRecordings_WhenScanned_ThenTheErrorNamesTheFolder) {
  const fs::path dir = testing::fresh_temp_dir("scan_empty");
  EXPECT_NE(error_of([&] { scan_recordings(dir); }).find(dir.string()), std::string::npos);
  EXPECT_NE(error_of([&] { scan_recordings(dir / "missing"); }).find("not a folder"), std::string::npos);
}

TEST(ScanRecordings, GivenEventsWithoutBoxes_WhenScanned_ThenTheErrorNamesTheMissingFile) {
  const fs::path dir = testing::fresh_temp_dir("scan_nobox");
  testing::write_synthetic_recording(dir, "a", {});
  fs::remove(dir / "a_bbox.npy");
  EXPECT_NE(error_of([&] { scan_recordings(dir); }).find("a_bbox.npy"), std::string::npos);
}

TEST(ScanRecordings, GivenSplits_WhenScanned_ThenRecordingsAreSortedWithTheirLightLevel) {
  const fs::path dir = testing::fresh_temp_dir("scan_splits");
  testing::SyntheticOptions o;
  o.duration_us = 20'000;
  testing::write_synthetic_dataset(dir, 3, 1, 0, o);
  const auto rec = scan_recordings(split_folder(dir, "train"));
  ASSERT_EQ(rec.size(), 3u);
  EXPECT_LT(rec[0].stem, rec[1].stem);
  EXPECT_EQ(rec[0].light, "100");
  EXPECT_EQ(rec[1].light, "50");
  EXPECT_TRUE(split_folder(dir, "test").empty());
  EXPECT_EQ(split_folder(dir / "train", "train"), dir / "train");  // a flat folder is training data
}

ev::Box box_at(uint64_t t, float x) {
  ev::Box b;
  b.t_us = t;
  b.x = x;
  b.y = 10;
  b.w = 20;
  b.h = 30;
  return b;
}

TEST(WindowLabels, GivenSensorTruth_WhenMappedToThePlane_ThenPaddedLikeTheInput) {
  const ev::PlaneMapping mapping({240, 180});
  const auto labels = to_plane(std::vector<ev::Box>{box_at(140, 3)}, mapping);
  ASSERT_EQ(labels.size(), 1u);
  // Pad mapping: +7 columns, +5 rows; nn::Box is (row, col, height, width).
  EXPECT_FLOAT_EQ(static_cast<float>(labels[0].col), 3 + 7);
  EXPECT_FLOAT_EQ(static_cast<float>(labels[0].row), 10 + 5);
  EXPECT_FLOAT_EQ(static_cast<float>(labels[0].height), 30);
  EXPECT_FLOAT_EQ(static_cast<float>(labels[0].width), 20);
}

// Issue 19's defect: windows shorter than the label period between two ticks were labelled empty
// with the gate in view (a third of the windows of a real-like set). Every window of a recording
// whose gate is always in view must have its truth.
TEST(RecordingWindowReader, GivenWindowsShorterThanTheLabelPeriod_WhenRead_ThenEveryWindowHasTheGate) {
  const fs::path dir = testing::fresh_temp_dir("windows_short");
  testing::SyntheticOptions o;
  o.duration_us = 100'000;
  o.tick_us = 10'000;           // 100 Hz labels
  o.events_per_tick = 10'000;   // 1 Mev/s: 3,000-event windows last 3 ms
  testing::write_synthetic_recording(dir, "r", o);
  const Recording rec = scan_recordings(dir)[0];
  WindowOptions w;
  w.window_events = 3'000;
  RecordingWindowReader reader(rec, w);
  EXPECT_EQ(reader.label_rule().period_us, 10'000);
  LabeledWindow win;
  int windows = 0;
  while (reader.next(win)) {
    ++windows;
    EXPECT_EQ(win.labels.size(), 1u) << "window " << win.index << " [" << win.first_t_us << ", " << win.last_t_us << "]";
    EXPECT_EQ(win.truth.size(), win.labels.size());
  }
  EXPECT_GT(windows, 20);
  // The old rule, still selectable for re-scoring old figures, labels many of them empty.
  w.labels = ev::LabelPolicy::Inside;
  RecordingWindowReader old(rec, w);
  int empty = 0;
  while (old.next(win)) empty += win.labels.empty() ? 1 : 0;
  EXPECT_GT(empty, windows / 3);
}

TEST(RecordingWindowReader, GivenARecording_WhenRead_ThenFullWindowsOnlyWithLabelsFromTheirTimeSpan) {
  const fs::path dir = testing::fresh_temp_dir("windows");
  testing::SyntheticOptions o;
  o.duration_us = 50'000;  // 10 ticks of 1,000 events
  testing::write_synthetic_recording(dir, "r", o);
  const Recording rec = scan_recordings(dir)[0];
  WindowOptions w;
  w.window_events = 3'000;
  EXPECT_EQ(count_windows(rec, w.window_events), 3u);  // 10,000 events: the last 1,000 dropped
  RecordingWindowReader reader(rec, w);
  LabeledWindow win;
  int n = 0;
  while (reader.next(win)) {
    EXPECT_EQ(win.events.size(), 3'000u);
    EXPECT_EQ(win.index, static_cast<uint64_t>(n));
    EXPECT_EQ(win.labels.size(), 1u);
    ++n;
  }
  EXPECT_EQ(n, 3);
  RecordingWindowReader skipper(rec, w);
  EXPECT_TRUE(skipper.skip(2));
  ASSERT_TRUE(skipper.next(win));
  EXPECT_EQ(win.index, 2u);
  EXPECT_FALSE(skipper.skip(1));
}

TEST(RecordingWindowReader, GivenATruncatedEventsFile_WhenRead_ThenTheErrorNamesTheFile) {
  const fs::path dir = testing::fresh_temp_dir("windows_truncated");
  testing::write_synthetic_recording(dir, "r", {});
  const fs::path dat = dir / "r_td.dat";
  fs::resize_file(dat, fs::file_size(dat) - 3);
  const Recording rec = scan_recordings(dir)[0];
  WindowOptions w;
  w.window_events = 1'000;
  const std::string err = error_of([&] {
    RecordingWindowReader reader(rec, w);
    LabeledWindow win;
    while (reader.next(win)) {
    }
  });
  EXPECT_NE(err.find("r_td.dat"), std::string::npos) << err;
}

TEST(RecordingWindowReader, GivenACorruptBoxesFile_WhenOpened_ThenTheErrorNamesTheFile) {
  const fs::path dir = testing::fresh_temp_dir("windows_badnpy");
  testing::write_synthetic_recording(dir, "r", {});
  std::ofstream(dir / "r_bbox.npy", std::ios::binary | std::ios::trunc) << "not numpy";
  const Recording rec = scan_recordings(dir)[0];
  const std::string err = error_of([&] { RecordingWindowReader reader(rec, {}); });
  EXPECT_NE(err.find("r_bbox.npy"), std::string::npos) << err;
}

}  // namespace
}  // namespace evrace::train
