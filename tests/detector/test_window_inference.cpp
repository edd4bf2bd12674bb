// Boxes in SENSOR pixels: a tiny model whose head is forced to one known plane box, mapped back
// through the pad and the resize mapping, clipped to the sensor; sensors that do not fit.
#include <gtest/gtest.h>

#include "detector_test_util.hpp"
#include "evrace/detector/window_inference.hpp"

namespace evrace::detector {
namespace {

using test::force_output;
using test::random_events;
using test::tiny_model;

WindowJob job_for(events::Resolution sensor, uint64_t seed) {
  WindowJob job;
  job.events = random_events(500, sensor.width, sensor.height, seed);
  job.sensor = sensor;
  job.first_t_ns = job.events.front().t_ns;
  job.last_t_ns = job.events.back().t_ns;
  job.stamp_ns = job.last_t_ns;
  job.reset_before = true;
  return job;
}

nn::DecodeOptions keep_above(double threshold) {
  nn::DecodeOptions d;
  d.confidence_threshold = threshold;
  return d;
}

TEST(WindowInference, GivenForcedPlaneBox_WhenPadMode_ThenSensorBoxIsShiftedByThePadding) {
  auto model = tiny_model();
  force_output(*model, nn::Box{16, 11, 20, 30}, 0.9);
  WindowInference inf(*model, events::PlaneMapping::Mode::Pad, keep_above(0.5));
  // 60 x 50 sensor in the 63 x 63 plane: offsets 6 rows, 1 column.
  const WindowResult r = inf.run(job_for({60, 50}, 1));
  ASSERT_EQ(r.detections.size(), 1u);
  const SensorDetection& d = r.detections[0];
  EXPECT_NEAR(d.x, 10.0, 1e-3);
  EXPECT_NEAR(d.y, 10.0, 1e-3);
  EXPECT_NEAR(d.w, 30.0, 1e-3);
  EXPECT_NEAR(d.h, 20.0, 1e-3);
  EXPECT_NEAR(d.score, 0.9, 1e-5);
  EXPECT_EQ(d.class_id, 0u);
  EXPECT_TRUE(r.ran);
  EXPECT_TRUE(r.state_reset);
  EXPECT_EQ(r.events, 500u);
  EXPECT_GT(r.active_sites, 0u);
}

TEST(WindowInference, GivenForcedPlaneBox_WhenResizeMode_ThenSensorBoxIsScaled) {
  auto model = tiny_model();
  force_output(*model, nn::Box{9, 12, 21, 15}, 0.8);
  WindowInference inf(*model, events::PlaneMapping::Mode::NearestResize, keep_above(0.5));
  // 126 x 189 sensor stretched to 63 x 63: x2 columns, x3 rows.
  const WindowResult r = inf.run(job_for({126, 189}, 2));
  ASSERT_EQ(r.detections.size(), 1u);
  const SensorDetection& d = r.detections[0];
  EXPECT_NEAR(d.x, 24.0, 1e-3);
  EXPECT_NEAR(d.y, 27.0, 1e-3);
  EXPECT_NEAR(d.w, 30.0, 1e-3);
  EXPECT_NEAR(d.h, 63.0, 1e-3);
}

TEST(WindowInference, GivenBoxReachingIntoThePadding_WhenMapped_ThenClippedToTheSensor) {
  auto model = tiny_model();
  force_output(*model, nn::Box{2, 0, 20, 30}, 0.9);  // rows 2..22 of the plane; sensor starts at 6
  WindowInference inf(*model, events::PlaneMapping::Mode::Pad, keep_above(0.5));
  const WindowResult r = inf.run(job_for({60, 50}, 3));
  ASSERT_EQ(r.detections.size(), 1u);
  EXPECT_NEAR(r.detections[0].x, 0.0, 1e-4);
  EXPECT_NEAR(r.detections[0].y, 0.0, 1e-4);
  EXPECT_NEAR(r.detections[0].w, 29.0, 1e-3);  // columns 0..30 of the plane = sensor -1..29
  EXPECT_NEAR(r.detections[0].h, 16.0, 1e-3);
}

TEST(WindowInference, GivenBoxEntirelyInThePadding_WhenMapped_ThenDropped) {
  auto model = tiny_model();
  force_output(*model, nn::Box{0, 20, 5, 20}, 0.9);  // rows 0..5: all padding
  WindowInference inf(*model, events::PlaneMapping::Mode::Pad, keep_above(0.5));
  EXPECT_TRUE(inf.run(job_for({60, 50}, 4)).detections.empty());
}

TEST(WindowInference, GivenScoreBelowThreshold_WhenRun_ThenNoDetection) {
  auto model = tiny_model();
  force_output(*model, nn::Box{16, 11, 20, 30}, 0.55);
  WindowInference inf(*model, events::PlaneMapping::Mode::Pad, keep_above(0.6));
  EXPECT_TRUE(inf.run(job_for({60, 50}, 5)).detections.empty());
}

TEST(WindowInference, GivenSensorLargerThanPlane_WhenPadMode_ThenErrorNamesBothSizes) {
  auto model = tiny_model();
  WindowInference inf(*model, events::PlaneMapping::Mode::Pad, keep_above(0.5));
  try {
    inf.run(job_for({240, 180}, 6));
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("240x180"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("63x63"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("resize"), std::string::npos) << e.what();
  }
}

TEST(WindowInference, GivenEventsAllOutsideTheSensor_WhenRun_ThenNetworkNotRunAndCounted) {
  auto model = tiny_model();
  WindowInference inf(*model, events::PlaneMapping::Mode::Pad, keep_above(0.0));
  WindowJob job = job_for({60, 50}, 7);
  for (events::Event& e : job.events) e.x = 100;
  const WindowResult r = inf.run(job);
  EXPECT_FALSE(r.ran);
  EXPECT_EQ(r.skipped_events, 500u);
  EXPECT_TRUE(r.detections.empty());
}

TEST(ToSensor, GivenPadMapping_WhenBoxesConverted_ThenOrderKept) {
  const events::PlaneMapping m({60, 50}, events::PlaneMapping::Mode::Pad, 63, 63);
  std::vector<nn::Detection> plane = {{{10, 10, 5, 5}, 0.9, 0}, {{20, 20, 5, 5}, 0.8, 0}};
  const auto s = to_sensor(plane, m);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_FLOAT_EQ(s[0].x, 9.0f);
  EXPECT_FLOAT_EQ(s[0].y, 4.0f);
  EXPECT_FLOAT_EQ(s[1].score, 0.8f);
}

}  // namespace
}  // namespace evrace::detector
