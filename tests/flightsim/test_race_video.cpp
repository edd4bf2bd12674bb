// The race video: frames at the configured rate of sim time, boxes drawn without blocking the
// caller, a clear error for a file that cannot be written.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <vector>

#include "evrace/flightsim/race_video.hpp"

namespace evrace::flightsim {
namespace {

namespace fs = std::filesystem;

std::vector<events::Event> some_events(int64_t t0_ns, int n) {
  std::vector<events::Event> out;
  for (int i = 0; i < n; ++i) {
    events::Event e;
    e.t_ns = t0_ns + i * 1000;
    e.x = static_cast<uint16_t>(i % 240);
    e.y = static_cast<uint16_t>((i / 240) % 180);
    e.p = static_cast<uint8_t>(i % 2);
    out.push_back(e);
  }
  return out;
}

TEST(RaceVideo, GivenOneSecondOfSimTime_WhenAddedIn10msSteps_ThenOneFramePerPeriodIsWritten) {
  const fs::path path = fs::temp_directory_path() / ("evrace_race_video_" + std::to_string(::getpid()) + ".avi");
  RaceVideoOptions options;
  options.fps = 25;
  RaceVideo video(path, {240, 180}, options);
  video.set_detections({{10, 20, 40, 30, 0.9F}});
  video.set_target(VideoBox{10, 20, 40, 30}, false);
  events::Box truth;
  truth.x = 12;
  truth.y = 18;
  truth.w = 38;
  truth.h = 32;
  for (int k = 0; k < 100; ++k) {
    const int64_t t = k * 10'000'000LL;
    const auto ev = some_events(t, 500);
    std::vector<events::Box> boxes = {truth};
    boxes[0].t_us = static_cast<uint64_t>(t / 1000);
    video.add(ev, boxes, t);
  }
  video.close();
  video.close();  // idempotent
  EXPECT_EQ(video.frames() + video.dropped_frames(), 25u);  // t = 0, 40, ..., 960 ms
  EXPECT_GT(video.frames(), 0u);
  EXPECT_GT(fs::file_size(path), 1000u);
  fs::remove(path);
}

TEST(RaceVideo, GivenAFolderThatDoesNotExist_WhenOpened_ThenTheErrorNamesThePath) {
  try {
    RaceVideo video("/nonexistent_dir_evrace/race.avi", {240, 180});
    ADD_FAILURE() << "opened a video in a missing folder";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent_dir_evrace/race.avi"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace evrace::flightsim
