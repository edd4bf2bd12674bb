#include <gtest/gtest.h>

#include <chrono>
#include <csignal>
#include <thread>

#include "evrace/core/clock.hpp"
#include "evrace/core/shutdown.hpp"

using evrace::core::ShutdownSignal;
using namespace std::chrono_literals;

TEST(Shutdown, GivenNoSignal_WhenWaiting_ThenTimesOutAndReturnsTrue) {
  ShutdownSignal stop;
  const auto t0 = evrace::core::monotonic_ns();
  EXPECT_TRUE(stop.wait_for(20ms));
  EXPECT_GE(evrace::core::monotonic_ns() - t0, 19'000'000);
  EXPECT_FALSE(stop.stop_requested());
}

TEST(Shutdown, GivenSigint_WhenWaiting_ThenReturnsFalseWithTheSignal) {
  ShutdownSignal stop;
  std::raise(SIGINT);
  EXPECT_TRUE(stop.stop_requested());
  EXPECT_FALSE(stop.wait_for(10s));  // returns at once
  EXPECT_EQ(stop.signal_number(), SIGINT);
}

TEST(Shutdown, GivenSigtermFromAnotherThread_WhenWaiting_ThenWaiterWakesUp) {
  ShutdownSignal stop;
  std::thread killer([] {
    std::this_thread::sleep_for(20ms);
    std::raise(SIGTERM);
  });
  const auto t0 = evrace::core::monotonic_ns();
  EXPECT_FALSE(stop.wait_for(10s));
  EXPECT_LT(evrace::core::monotonic_ns() - t0, 5'000'000'000LL);
  killer.join();
  EXPECT_EQ(stop.signal_number(), SIGTERM);
}

TEST(Shutdown, GivenRequestStop_WhenWaiting_ThenStops) {
  ShutdownSignal stop;
  stop.request_stop();
  EXPECT_FALSE(stop.wait_for(1s));
}

TEST(Shutdown, GivenOneInstance_WhenSecondCreated_ThenLogicError) {
  ShutdownSignal stop;
  EXPECT_THROW(ShutdownSignal second, std::logic_error);
}

TEST(ShutdownDeathTest, GivenSecondSigint_WhenStopping_ThenProcessExitsAt130) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  EXPECT_EXIT(
      {
        ShutdownSignal stop;
        std::raise(SIGINT);
        std::raise(SIGINT);
        std::this_thread::sleep_for(5s);
      },
      testing::ExitedWithCode(128 + SIGINT), "");
}
