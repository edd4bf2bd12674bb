// Every message type survives serialise -> deserialise with every field set.
#include <gtest/gtest.h>

#include <cmath>

#include "cdr_helpers.hpp"
#include "evrace/msgs/schemas.hpp"
#include "px4_msgs/msg/TrajectorySetpointPubSubTypes.h"
#include "sample_messages.hpp"

namespace evrace::msgs::test {
namespace {

TEST(RoundTrip, GivenEverySampleMessage_WhenSerialisedAndDeserialised_ThenValueAndBytesAgree)
{
  for (const auto& c : all_type_cases()) {
    SCOPED_TRACE(c.label);
    EXPECT_EQ(c.round_trip_error(), "");
  }
}

TEST(RoundTrip, GivenEveryGeneratedType_WhenListed_ThenASampleCoversIt)
{
  for (const auto& name : ros2_type_names()) {
    bool covered = false;
    for (const auto& c : all_type_cases()) {
      covered = covered || c.ros_type == name;
    }
    EXPECT_TRUE(covered) << name << " has no sample in sample_messages.cpp";
  }
}

TEST(RoundTrip, GivenEverySample_WhenAnyProperPrefixIsDeserialised_ThenNoCrashAndNoFalseAccept)
{
  // Types ending in a variable-length field must reject every truncation; all must not crash.
  for (const auto& c : all_type_cases()) {
    SCOPED_TRACE(c.label);
    const auto bytes = c.sample_cdr();
    for (std::size_t n = 0; n < bytes.size(); ++n) {
      const std::vector<std::uint8_t> prefix(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(n));
      EXPECT_FALSE(c.accepts(prefix)) << "accepted a " << n << "-byte prefix of " << bytes.size();
    }
  }
}

TEST(RoundTrip, GivenSetpointWithNaN_WhenRoundTripped_ThenNaNMeansNotControlledSurvives)
{
  px4_msgs::msg::TrajectorySetpoint sp;
  sp.position({std::nanf(""), 1.0F, 2.0F});
  sp.yaw(std::nanf(""));
  px4_msgs::msg::TrajectorySetpoint back;
  ASSERT_TRUE(deserialize<px4_msgs::msg::TrajectorySetpointPubSubType>(
      serialize<px4_msgs::msg::TrajectorySetpointPubSubType>(sp), back));
  EXPECT_TRUE(std::isnan(back.position()[0]));
  EXPECT_EQ(back.position()[1], 1.0F);
  EXPECT_TRUE(std::isnan(back.yaw()));
}

}  // namespace
}  // namespace evrace::msgs::test
