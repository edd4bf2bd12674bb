// DDS type names must be ROS 2's so that ROS 2 peers match our topics.
#include <gtest/gtest.h>

#include <stdexcept>

#include "evrace/msgs/schemas.hpp"
#include "sample_messages.hpp"

namespace evrace::msgs::test {
namespace {

TEST(TypeNames, GivenRosTypeName_WhenConvertedToDds_ThenRos2ManglingIsUsed)
{
  EXPECT_EQ(dds_type_name("event_camera_msgs/msg/EventPacket"), "event_camera_msgs::msg::dds_::EventPacket_");
  EXPECT_EQ(dds_type_name("std_msgs/Header"), "std_msgs::msg::dds_::Header_");
  EXPECT_EQ(dds_type_name("px4_msgs/msg/VehicleOdometry"), "px4_msgs::msg::dds_::VehicleOdometry_");
}

TEST(TypeNames, GivenMalformedRosTypeName_WhenConvertedToDds_ThenInvalidArgumentNamesIt)
{
  for (const char* bad : {"", "EventPacket", "pkg/srv/Type", "pkg/msg/", "/msg/T", "pkg/msg/T/U", "pkg/msg/9T"}) {
    try {
      (void)dds_type_name(bad);
      ADD_FAILURE() << "accepted \"" << bad << "\"";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("\"" + std::string(bad) + "\""), std::string::npos) << e.what();
    }
  }
}

TEST(TypeNames, GivenEveryGeneratedPubSubType_WhenNamed_ThenNameIsRos2DdsName)
{
  for (const auto& c : all_type_cases()) {
    EXPECT_EQ(c.dds_name, dds_type_name(c.ros_type)) << c.label;
  }
  // The exact form INTEROP.md requires, spelled out once.
  bool found = false;
  for (const auto& c : all_type_cases()) {
    if (c.ros_type == "event_camera_msgs/msg/EventPacket") {
      EXPECT_EQ(c.dds_name, "event_camera_msgs::msg::dds_::EventPacket_");
      found = true;
    }
  }
  EXPECT_TRUE(found);
}

TEST(TypeNames, GivenTypeList_WhenListed_ThenEachTypeOnceWithItsOwnText)
{
  const auto names = ros2_type_names();
  EXPECT_EQ(names.size(), 30U);
  for (std::size_t i = 0; i < names.size(); ++i) {
    for (std::size_t j = i + 1; j < names.size(); ++j) {
      EXPECT_NE(names[i], names[j]);
    }
    EXPECT_TRUE(ros2msg_text(names[i]).has_value()) << names[i];
  }
}

}  // namespace
}  // namespace evrace::msgs::test
