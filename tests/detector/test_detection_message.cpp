// WindowResult -> vision_msgs/Detection2DArray and back: stamp, frame, centre/size in sensor
// pixels, class "gate", score.
#include <gtest/gtest.h>

#include "evrace/core/time_msg.hpp"
#include "evrace/detector/detection_message.hpp"

namespace evrace::detector {
namespace {

TEST(DetectionMessage, GivenResultWithTwoBoxes_WhenFilled_ThenFieldsFollowVisionMsgs) {
  WindowResult r;
  r.stamp_ns = 1'700'000'000'123'456'789;
  r.detections = {{10, 20, 30, 40, 0.9f, 0}, {1, 2, 3, 4, 0.7f, 0}};
  vision_msgs::msg::Detection2DArray msg;
  fill_detection_array(r, "cam0", msg);
  EXPECT_EQ(core::from_time_msg(msg.header().stamp()), r.stamp_ns);
  EXPECT_EQ(msg.header().frame_id(), "cam0");
  ASSERT_EQ(msg.detections().size(), 2u);
  const auto& d = msg.detections()[0];
  EXPECT_EQ(core::from_time_msg(d.header().stamp()), r.stamp_ns);
  EXPECT_DOUBLE_EQ(d.bbox().center().position().x(), 25.0);
  EXPECT_DOUBLE_EQ(d.bbox().center().position().y(), 40.0);
  EXPECT_DOUBLE_EQ(d.bbox().size_x(), 30.0);
  EXPECT_DOUBLE_EQ(d.bbox().size_y(), 40.0);
  ASSERT_EQ(d.results().size(), 1u);
  EXPECT_EQ(d.results()[0].hypothesis().class_id(), "gate");
  EXPECT_NEAR(d.results()[0].hypothesis().score(), 0.9, 1e-6);

  const auto back = read_detection_array(msg);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_FLOAT_EQ(back[1].x, 1);
  EXPECT_FLOAT_EQ(back[1].y, 2);
  EXPECT_FLOAT_EQ(back[1].w, 3);
  EXPECT_FLOAT_EQ(back[1].h, 4);
  EXPECT_FLOAT_EQ(back[1].score, 0.7f);
}

TEST(DetectionMessage, GivenNoDetections_WhenFilledOverAnOldMessage_ThenEmptyArray) {
  vision_msgs::msg::Detection2DArray msg;
  WindowResult r;
  r.detections = {{1, 1, 1, 1, 0.5f, 0}};
  fill_detection_array(r, "a", msg);
  r.detections.clear();
  fill_detection_array(r, "a", msg);
  EXPECT_TRUE(msg.detections().empty());
}

}  // namespace
}  // namespace evrace::detector
