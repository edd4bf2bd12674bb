// Windowing of the detector: N-event windows across packet boundaries, and the sequence breaks
// (time jump, resolution change, explicit break) that discard pending events and mark a reset.
#include <gtest/gtest.h>

#include "detector_test_util.hpp"
#include "evrace/detector/window_assembler.hpp"

namespace evrace::detector {
namespace {

using test::random_events;
constexpr events::Resolution kSensor{60, 50};
constexpr int64_t kGapNs = 50'000'000;  // 50 ms

TEST(WindowAssembler, GivenPacketsOfOddSizes_WhenPushed_ThenWindowsOf10kEventsSpanPacketBoundaries) {
  const auto ev = random_events(25'000, 60, 50, 1);
  WindowAssembler a(10'000, kGapNs);
  std::vector<WindowJob> out;
  for (size_t i = 0; i < ev.size(); i += 3333) {
    const size_t n = std::min<size_t>(3333, ev.size() - i);
    a.push(std::span(ev).subspan(i, n), kSensor, 0, out);
  }
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(a.pending(), 5000u);
  for (size_t w = 0; w < 2; ++w) {
    ASSERT_EQ(out[w].events.size(), 10'000u);
    EXPECT_EQ(out[w].index, w);
    EXPECT_TRUE(std::equal(out[w].events.begin(), out[w].events.end(), ev.begin() + 10'000 * w));
    EXPECT_EQ(out[w].first_t_ns, ev[10'000 * w].t_ns);
    EXPECT_EQ(out[w].last_t_ns, ev[10'000 * w + 9'999].t_ns);
    EXPECT_EQ(out[w].sensor, kSensor);
  }
  EXPECT_TRUE(out[0].reset_before);  // the first window starts a sequence
  EXPECT_FALSE(out[1].reset_before);
  EXPECT_EQ(a.finish(), 5000u);
}

TEST(WindowAssembler, GivenHostOffset_WhenWindowCompletes_ThenStampIsLastEventPlusOffset) {
  const auto ev = random_events(100, 60, 50, 2, 1000);
  WindowAssembler a(100, kGapNs);
  std::vector<WindowJob> out;
  a.push(ev, kSensor, 5'000'000'000, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].stamp_ns, ev.back().t_ns + 5'000'000'000);
}

TEST(WindowAssembler, GivenPauseLongerThanMaxGap_WhenPushed_ThenPendingDiscardedAndNextWindowResets) {
  auto ev = random_events(1500, 60, 50, 3);
  auto late = random_events(1000, 60, 50, 4, 1'000'000);  // 1 s later
  ev.insert(ev.end(), late.begin(), late.end());
  WindowAssembler a(1000, kGapNs);
  std::vector<WindowJob> out;
  a.push(ev, kSensor, 0, out);  // the jump lies inside one chunk
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[1].first_t_ns, late.front().t_ns);  // the 500 events before the jump are gone
  EXPECT_TRUE(out[1].reset_before);
  EXPECT_EQ(a.counters().time_jumps, 1u);
  EXPECT_EQ(a.counters().discarded_events, 500u);
}

TEST(WindowAssembler, GivenTimeGoingBackwards_WhenPushed_ThenCountedAsTimeJump) {
  WindowAssembler a(1000, kGapNs);
  std::vector<WindowJob> out;
  a.push(random_events(10, 60, 50, 5, 5000), kSensor, 0, out);
  a.push(random_events(10, 60, 50, 6, 0), kSensor, 0, out);
  EXPECT_EQ(a.counters().time_jumps, 1u);
  EXPECT_EQ(a.pending(), 10u);
}

TEST(WindowAssembler, GivenJumpResetsOff_WhenPaused_ThenOnlyCountedAndWindowsContinue) {
  auto ev = random_events(1500, 60, 50, 3);
  auto late = random_events(500, 60, 50, 4, 1'000'000);
  ev.insert(ev.end(), late.begin(), late.end());
  WindowAssembler a(1000, kGapNs, /*reset_on_time_jump=*/false);
  std::vector<WindowJob> out;
  a.push(ev, kSensor, 0, out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_FALSE(out[1].reset_before);
  EXPECT_EQ(out[1].first_t_ns, ev[1000].t_ns);  // the window straddles the pause
  EXPECT_EQ(a.counters().time_jumps, 1u);
  EXPECT_EQ(a.counters().discarded_events, 0u);
}

TEST(WindowAssembler, GivenResolutionChange_WhenPushed_ThenPendingDiscardedAndResetCounted) {
  WindowAssembler a(1000, kGapNs);
  std::vector<WindowJob> out;
  a.push(random_events(1200, 60, 50, 7), kSensor, 0, out);
  a.push(random_events(1000, 40, 40, 8, 1200), {40, 40}, 0, out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[1].sensor, (events::Resolution{40, 40}));
  EXPECT_TRUE(out[1].reset_before);
  EXPECT_EQ(a.counters().resolution_changes, 1u);
  EXPECT_EQ(a.counters().discarded_events, 200u);
}

TEST(WindowAssembler, GivenBreakSequence_WhenNextWindowCompletes_ThenItStartsASequence) {
  WindowAssembler a(1000, kGapNs);
  std::vector<WindowJob> out;
  a.push(random_events(1300, 60, 50, 9), kSensor, 0, out);
  a.break_sequence();
  a.push(random_events(1000, 60, 50, 10, 1300), kSensor, 0, out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_TRUE(out[1].reset_before);
  EXPECT_EQ(out[1].first_t_ns, 1300 * 1000);
  EXPECT_EQ(a.counters().breaks, 1u);
}

TEST(WindowAssembler, GivenBadSettings_WhenConstructed_ThenThrows) {
  EXPECT_THROW(WindowAssembler(0, kGapNs), std::invalid_argument);
  EXPECT_THROW(WindowAssembler(10, 0), std::invalid_argument);
}

}  // namespace
}  // namespace evrace::detector
