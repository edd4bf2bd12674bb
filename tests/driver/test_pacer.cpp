#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>

#include "evrace/driver/clock.hpp"
#include "evrace/driver/pacer.hpp"

namespace evrace::driver {
namespace {

constexpr int64_t kStart = 1'700'000'000'000'000'000;  // some host time in ns

TEST(Pacer, GivenRealTime_WhenWaitingForLaterSensorTimes_ThenHostTimeAdvancesOneToOne) {
  FakeClock clock(kStart);
  Pacer pacer(PaceMode::RealTime, 123.0 /* ignored */, clock);
  std::atomic<bool> stop{false};
  EXPECT_EQ(pacer.host_time_ns(5'000'000), kStart);  // anchors sensor 5 ms to now
  ASSERT_TRUE(pacer.wait_until(6'000'000, stop));
  EXPECT_EQ(clock.now_ns(), kStart + 1'000'000);
  ASSERT_TRUE(pacer.wait_until(9'500'000, stop));
  EXPECT_EQ(clock.now_ns(), kStart + 4'500'000);
  EXPECT_EQ(pacer.host_time_ns(7'000'000), kStart + 2'000'000);
  EXPECT_EQ(pacer.last_lateness_ns(), 0);
}

TEST(Pacer, GivenRateFactor4_WhenWaiting_ThenHostTimeRunsAQuarterOfSensorTime) {
  FakeClock clock(kStart);
  Pacer pacer(PaceMode::Scaled, 4.0, clock);
  std::atomic<bool> stop{false};
  pacer.host_time_ns(0);
  ASSERT_TRUE(pacer.wait_until(40'000'000, stop));
  EXPECT_EQ(clock.now_ns(), kStart + 10'000'000);
  Pacer slow(PaceMode::Scaled, 0.5, clock);
  const int64_t t0 = clock.now_ns();
  slow.host_time_ns(0);
  ASSERT_TRUE(slow.wait_until(1'000'000, stop));
  EXPECT_EQ(clock.now_ns(), t0 + 2'000'000);
}

TEST(Pacer, GivenAsFastAsPossible_WhenWaiting_ThenNeverSleeps) {
  FakeClock clock(kStart);
  Pacer pacer(PaceMode::AsFastAsPossible, 1.0, clock);
  std::atomic<bool> stop{false};
  ASSERT_TRUE(pacer.wait_until(0, stop));
  ASSERT_TRUE(pacer.wait_until(3'600'000'000'000, stop));
  EXPECT_EQ(clock.sleeps(), 0);
  EXPECT_EQ(clock.now_ns(), kStart);
  clock.advance_ns(17);
  EXPECT_EQ(pacer.host_time_ns(99), kStart + 17);  // stamps are the release time
}

TEST(Pacer, GivenALongGap_WhenWaiting_ThenSleepsInSlicesAndStopsWhenAsked) {
  FakeClock clock(kStart);
  Pacer pacer(PaceMode::RealTime, 1.0, clock);
  std::atomic<bool> stop{false};
  pacer.host_time_ns(0);
  ASSERT_TRUE(pacer.wait_until(1'000'000'000, stop));  // 1 s gap
  EXPECT_GE(clock.sleeps(), 50);                        // slices of at most 20 ms
  stop = true;
  EXPECT_FALSE(pacer.wait_until(2'000'000'000, stop));
  EXPECT_LT(clock.now_ns(), kStart + 2'000'000'000);
}

TEST(Pacer, GivenTheClockIsAlreadyPastDue_WhenWaiting_ThenReturnsAtOnceAndReportsLateness) {
  FakeClock clock(kStart);
  Pacer pacer(PaceMode::RealTime, 1.0, clock);
  std::atomic<bool> stop{false};
  pacer.host_time_ns(0);
  clock.advance_ns(3'000'000);
  ASSERT_TRUE(pacer.wait_until(1'000'000, stop));
  EXPECT_EQ(clock.sleeps(), 0);
  EXPECT_EQ(pacer.last_lateness_ns(), 2'000'000);
}

TEST(Pacer, GivenModeNames_WhenParsed_ThenRoundTripAndRejectUnknown) {
  for (PaceMode m : {PaceMode::RealTime, PaceMode::Scaled, PaceMode::AsFastAsPossible}) {
    EXPECT_EQ(parse_pace_mode(pace_mode_name(m)), m);
  }
  EXPECT_FALSE(parse_pace_mode("fast").has_value());
  FakeClock clock;
  EXPECT_THROW(Pacer(PaceMode::Scaled, 0.0, clock), std::invalid_argument);
  EXPECT_THROW(Pacer(PaceMode::Scaled, -1.0, clock), std::invalid_argument);
}

}  // namespace
}  // namespace evrace::driver
