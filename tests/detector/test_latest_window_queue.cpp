// Latest wins between the subscription and the inference thread: replaced windows are counted
// as dropped and (reset_on_drop) the survivor restarts the sequence.
#include <gtest/gtest.h>

#include <thread>

#include "evrace/detector/latest_window_queue.hpp"

namespace evrace::detector {
namespace {

WindowJob job(uint64_t index, bool reset = false) {
  WindowJob j;
  j.index = index;
  j.reset_before = reset;
  return j;
}

TEST(LatestWindowQueue, GivenSlowConsumer_WhenFiveWindowsArrive_ThenNewestTakenAndFourDropped) {
  LatestWindowQueue q(true);
  for (uint64_t i = 0; i < 5; ++i) q.put(job(i));
  const auto got = q.take(std::chrono::milliseconds(0));
  ASSERT_TRUE(got);
  EXPECT_EQ(got->index, 4u);
  EXPECT_TRUE(got->reset_before);  // the skipped windows broke the recurrence
  EXPECT_EQ(q.dropped(), 4u);
  EXPECT_EQ(q.put_count(), 5u);
  EXPECT_FALSE(q.take(std::chrono::milliseconds(0)));
}

TEST(LatestWindowQueue, GivenConsumerKeepingUp_WhenWindowsArrive_ThenNoneDroppedNoReset) {
  LatestWindowQueue q(true);
  for (uint64_t i = 0; i < 3; ++i) {
    q.put(job(i));
    const auto got = q.take(std::chrono::milliseconds(0));
    ASSERT_TRUE(got);
    EXPECT_EQ(got->index, i);
    EXPECT_FALSE(got->reset_before);
  }
  EXPECT_EQ(q.dropped(), 0u);
}

TEST(LatestWindowQueue, GivenResetOnDropOff_WhenDropped_ThenStateCarriedUnlessTheDroppedOneReset) {
  LatestWindowQueue q(false);
  q.put(job(0));
  q.put(job(1));
  auto got = q.take(std::chrono::milliseconds(0));
  ASSERT_TRUE(got);
  EXPECT_FALSE(got->reset_before);
  // A dropped window that started a sequence hands its reset on.
  q.put(job(2, true));
  q.put(job(3));
  got = q.take(std::chrono::milliseconds(0));
  ASSERT_TRUE(got);
  EXPECT_EQ(got->index, 3u);
  EXPECT_TRUE(got->reset_before);
  EXPECT_EQ(q.dropped(), 2u);
}

TEST(LatestWindowQueue, GivenWaitingConsumer_WhenPutOrClosed_ThenItWakes) {
  LatestWindowQueue q;
  std::thread producer([&q] {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    q.put(job(7));
  });
  const auto got = q.take(std::chrono::seconds(10));
  producer.join();
  ASSERT_TRUE(got);
  EXPECT_EQ(got->index, 7u);
  std::thread closer([&q] {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
    q.close();
  });
  const auto start = std::chrono::steady_clock::now();
  EXPECT_FALSE(q.take(std::chrono::seconds(10)));
  closer.join();
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
}

TEST(LatestWindowQueue, GivenLosslessMode_WhenProducerIsFaster_ThenItWaitsAndNothingIsDropped) {
  LatestWindowQueue q(true, /*lossless=*/true);
  std::thread producer([&q] {
    for (uint64_t i = 0; i < 20; ++i) q.put(job(i));
  });
  for (uint64_t i = 0; i < 20; ++i) {
    const auto got = q.take(std::chrono::seconds(10));
    ASSERT_TRUE(got);
    EXPECT_EQ(got->index, i);
    EXPECT_FALSE(got->reset_before);
  }
  producer.join();
  EXPECT_EQ(q.dropped(), 0u);
}

TEST(LatestWindowQueue, GivenLosslessProducerWaiting_WhenClosed_ThenPutReturns) {
  LatestWindowQueue q(true, true);
  q.put(job(0));
  std::thread producer([&q] { q.put(job(1)); });  // waits: window 0 not taken
  std::this_thread::sleep_for(std::chrono::milliseconds(20));
  q.close();
  producer.join();  // would hang if close() did not wake it
  EXPECT_EQ(q.dropped(), 0u);
}

}  // namespace
}  // namespace evrace::detector
