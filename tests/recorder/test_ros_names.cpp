#include <gtest/gtest.h>

#include "evrace/recorder/ros_names.hpp"

namespace evrace::recorder {

TEST(RosNames, GivenRosDdsTopic_WhenMapped_ThenRosNameHasLeadingSlash) {
  EXPECT_EQ(ros_topic_from_dds("rt/event_camera/events"), "/event_camera/events");
  EXPECT_EQ(ros_topic_from_dds("rt/fmu/in/trajectory_setpoint"), "/fmu/in/trajectory_setpoint");
}

TEST(RosNames, GivenServiceOrPlainDdsTopic_WhenMapped_ThenNotARosTopic) {
  EXPECT_FALSE(ros_topic_from_dds("rq/add_two_intsRequest"));
  EXPECT_FALSE(ros_topic_from_dds("ros_discovery_info"));
  EXPECT_FALSE(ros_topic_from_dds("rt/"));
}

TEST(RosNames, GivenDdsTypeName_WhenMapped_ThenRosTypeName) {
  EXPECT_EQ(ros_type_from_dds("event_camera_msgs::msg::dds_::EventPacket_"), "event_camera_msgs/msg/EventPacket");
  EXPECT_EQ(ros_type_from_dds("px4_msgs::msg::dds_::TrajectorySetpoint_"), "px4_msgs/msg/TrajectorySetpoint");
  EXPECT_FALSE(ros_type_from_dds("HelloWorld"));
  EXPECT_FALSE(ros_type_from_dds("pkg::msg::dds_::T"));  // no trailing underscore
  EXPECT_FALSE(ros_type_from_dds("a::b::msg::dds_::T_"));
}

TEST(RosNames, GivenTopicAndNamespaceLists_WhenSelecting_ThenExactNamesAndWholeNamespaces) {
  EXPECT_TRUE(topic_selected("/x", {}, {}));
  EXPECT_TRUE(topic_selected("/a/b", {"/a/b"}, {}));
  EXPECT_FALSE(topic_selected("/a/bc", {"/a/b"}, {}));
  EXPECT_TRUE(topic_selected("/fmu/out/odom", {}, {"/fmu"}));
  EXPECT_TRUE(topic_selected("/fmu/out/odom", {}, {"/fmu/"}));
  EXPECT_FALSE(topic_selected("/fmux/a", {}, {"/fmu"}));
  EXPECT_TRUE(topic_selected("/anything", {}, {"/"}));
}

}  // namespace evrace::recorder
