#include <gtest/gtest.h>

#include <cstdint>

#include "evrace/core/clock.hpp"
#include "evrace/core/logging.hpp"
#include "evrace/core/time_msg.hpp"

using namespace evrace::core;

TEST(Clock, GivenNanoseconds_WhenConvertedToRosTime_ThenNanosecIsNonNegativeAndRoundTrips) {
  for (std::int64_t ns :
       {0LL, 1LL, 999'999'999LL, 1'700'000'000'000'000'123LL, -1LL, -1'500'000'000LL}) {
    const RosTime t = to_ros_time(ns);
    EXPECT_LT(t.nanosec, 1'000'000'000u);
    EXPECT_EQ(from_ros_time(t), ns);
  }
  EXPECT_EQ(to_ros_time(-1).sec, -1);
  EXPECT_EQ(to_ros_time(-1).nanosec, 999'999'999u);
  const auto msg = to_time_msg(1'700'000'000'000'000'123LL);
  EXPECT_EQ(msg.sec(), 1'700'000'000);
  EXPECT_EQ(msg.nanosec(), 123u);
  EXPECT_EQ(from_time_msg(msg), 1'700'000'000'000'000'123LL);
}

TEST(Clock, GivenTwoReadings_WhenCompared_ThenMonotonicNeverGoesBackAndWallIsAfter2023) {
  const auto a = monotonic_ns();
  const auto b = monotonic_ns();
  EXPECT_LE(a, b);
  EXPECT_GT(now_ns(), 1'672'531'200'000'000'000LL);  // 2023-01-01
}

TEST(Logging, GivenMessage_WhenFormatted_ThenLineHasTimeLevelNodeAndText) {
  EXPECT_EQ(format_log_line(LogLevel::warn, "driver", 12'345'678'901LL, "late by 3 ms"),
            "[   12.345678] [WARN] [driver]: late by 3 ms\n");
}

TEST(Logging, GivenLevelText_WhenParsed_ThenKnownLevelsAcceptedOthersRejected) {
  EXPECT_EQ(parse_log_level("debug"), LogLevel::debug);
  EXPECT_EQ(parse_log_level("ERROR"), LogLevel::error);
  EXPECT_THROW(parse_log_level("verbose"), std::invalid_argument);
}

TEST(Logging, GivenLevelWarn_WhenCheckingEnabled_ThenLowerLevelsAreOff) {
  const LogLevel saved = log_level();
  set_log_level(LogLevel::warn);
  Logger log("test");
  EXPECT_FALSE(log.enabled(LogLevel::info));
  EXPECT_TRUE(log.enabled(LogLevel::warn));
  EXPECT_TRUE(log.enabled(LogLevel::error));
  set_log_level(LogLevel::off);
  EXPECT_FALSE(log.enabled(LogLevel::error));
  set_log_level(saved);
}
