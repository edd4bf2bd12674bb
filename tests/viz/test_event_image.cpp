#include <gtest/gtest.h>

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>
#include <vector>

#include "evrace/viz/event_image.hpp"

namespace evrace::viz {
namespace {

std::filesystem::path temp_dir(const char* name) {
  const auto dir = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

TEST(EventImage, GivenOnAndOffEventsWhenDrawnThenBlueRedAndWhiteBackground) {
  const std::vector<events::Event> ev = {
      {10, 1, 2, 1}, {20, 1, 2, 1}, {30, 3, 0, 0}, {40, 3, 0, 0}, {50, 2, 2, 1}, {60, 99, 0, 1}};
  const Image img = event_image(ev, {4, 3});
  ASSERT_EQ(img.width, 4u);
  ASSERT_EQ(img.height, 3u);
  const EventImageOptions o;
  const Colour bg = img.at(0, 0), on = img.at(1, 2), off = img.at(3, 0), half = img.at(2, 2);
  EXPECT_EQ(bg.b, 255);
  EXPECT_EQ(bg.r, 255);
  EXPECT_EQ(on.b, o.on.b);  // 2 events = saturation_count: the full ON colour
  EXPECT_EQ(on.r, o.on.r);
  EXPECT_EQ(off.r, o.off.r);
  EXPECT_EQ(off.b, o.off.b);
  EXPECT_GT(half.r, on.r);  // one ON event: halfway to blue
  EXPECT_LT(half.r, 255);
}

TEST(EventImage, GivenHistogramWhenDrawnThenSameAsFromEvents) {
  const std::vector<events::Event> ev = {{10, 5, 6, 1}, {20, 7, 1, 0}, {30, 7, 1, 0}};
  events::Histogram h(8, 10);
  h.add(ev);
  EXPECT_EQ(event_image(h).bgr, event_image(ev, {10, 8}).bgr);
}

TEST(EventImage, GivenBadSaturationWhenDrawnThenClearError) {
  EventImageOptions o;
  o.saturation_count = 0;
  EXPECT_THROW(event_image(std::vector<events::Event>{}, {4, 4}, o), std::invalid_argument);
  EXPECT_THROW(upscale(Image(2, 2), 0), std::invalid_argument);
}

TEST(EventImage, GivenUpscaleAndBoxWhenDrawnThenPixelsRepeatAndOutlineIsDrawn) {
  const std::vector<events::Event> ev = {{10, 1, 1, 1}, {11, 1, 1, 1}};
  Image big = upscale(event_image(ev, {8, 6}), 4);
  ASSERT_EQ(big.width, 32u);
  ASSERT_EQ(big.height, 24u);
  EXPECT_EQ(big.at(4, 4).b, big.at(7, 7).b);
  EXPECT_EQ(big.at(8, 8).r, 255);
  std::vector<events::Box> truth(1);
  truth[0].x = 3;
  truth[0].y = 2;
  truth[0].w = 4;
  truth[0].h = 3;
  const auto boxes = labeled(truth);
  ASSERT_EQ(boxes.size(), 1u);
  EXPECT_EQ(boxes[0].label, "gate");
  EXPECT_LT(boxes[0].score, 0);  // confidence 1: no score shown
  draw_boxes(big, boxes, 4.0f);
  const Colour edge = big.at(12 + 6, 8);  // top edge of the box (y = 2 * 4)
  EXPECT_EQ(edge.g, 160);
  EXPECT_EQ(edge.r, 0);
}

TEST(EventImage, GivenImageWhenWrittenAsPngThenOpenCvReadsTheSamePixels) {
  const auto dir = temp_dir("evrace_test_event_image_png");
  const std::vector<events::Event> ev = {{10, 3, 2, 1}, {20, 0, 0, 0}};
  const Image img = event_image(ev, {5, 4});
  write_png(img, dir / "a.png");
  const cv::Mat m = cv::imread((dir / "a.png").string(), cv::IMREAD_COLOR);
  ASSERT_EQ(m.cols, 5);
  ASSERT_EQ(m.rows, 4);
  EXPECT_EQ(std::vector<uint8_t>(m.data, m.data + m.total() * 3), img.bgr);
  EXPECT_THROW(write_png(img, dir / "missing" / "b.png"), std::runtime_error);
  std::filesystem::remove_all(dir);
}

TEST(EventImage, GivenFramesWhenWrittenAsVideoThenOpenCvReadsThemBack) {
  const auto dir = temp_dir("evrace_test_event_image_avi");
  {
    VideoWriter video(dir / "v.avi", 10.0, 64, 48);
    for (int i = 0; i < 5; ++i) video.write(Image(64, 48, {static_cast<uint8_t>(i * 40), 0, 0}));
    EXPECT_THROW(video.write(Image(32, 32)), std::runtime_error);
    EXPECT_EQ(video.frames(), 5u);
  }
  cv::VideoCapture cap((dir / "v.avi").string());
  ASSERT_TRUE(cap.isOpened());
  int frames = 0;
  cv::Mat f;
  while (cap.read(f)) ++frames;
  EXPECT_EQ(frames, 5);
  EXPECT_THROW(VideoWriter(dir / "missing" / "v.avi", 10.0, 64, 48), std::runtime_error);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace evrace::viz
