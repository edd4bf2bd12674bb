// Count and time windowers: boundaries independent of how the stream is chunked, zero-copy
// spans, dropped trailing windows, empty windows, late events.

#include <gtest/gtest.h>

#include <stdexcept>

#include "evrace/events/window.hpp"

namespace evrace::events {
namespace {

std::vector<Event> ramp(size_t n, int64_t step_ns = 1000) {
  std::vector<Event> events;
  for (size_t i = 0; i < n; ++i) {
    events.push_back(Event{static_cast<int64_t>(i) * step_ns, static_cast<uint16_t>(i % 240),
                           static_cast<uint16_t>(i % 180), static_cast<uint8_t>(i % 2)});
  }
  return events;
}

struct Collected {
  std::vector<std::vector<Event>> windows;
  std::vector<Window> meta;
  WindowCallback callback() {
    return [this](const Window& w) {
      windows.emplace_back(w.events.begin(), w.events.end());
      meta.push_back(w);
    };
  }
};

// Pushes events in chunks of chunk_size (the last one shorter).
template <typename Windower>
void push_chunked(Windower& windower, const std::vector<Event>& events, size_t chunk_size,
                  const WindowCallback& cb) {
  for (size_t i = 0; i < events.size(); i += chunk_size) {
    // A fresh copy per chunk: the windower must not keep pointers into a chunk it was given.
    const std::vector<Event> chunk(events.begin() + static_cast<ptrdiff_t>(i),
                                   events.begin() + static_cast<ptrdiff_t>(std::min(events.size(), i + chunk_size)));
    windower.push(chunk, cb);
  }
}

TEST(CountWindower, GivenDefault_WhenConstructed_ThenTenThousandEvents) {
  EXPECT_EQ(CountWindower().window_events(), 10'000U);
}

TEST(CountWindower, GivenAnyChunking_WhenPushed_ThenSameCompleteWindowsAndPartialDropped) {
  const auto events = ramp(25);
  for (size_t chunk = 1; chunk <= 26; ++chunk) {
    CountWindower windower(10);
    Collected got;
    push_chunked(windower, events, chunk, got.callback());
    ASSERT_EQ(got.windows.size(), 2U) << "chunk " << chunk;
    EXPECT_EQ(got.windows[0], std::vector<Event>(events.begin(), events.begin() + 10));
    EXPECT_EQ(got.windows[1], std::vector<Event>(events.begin() + 10, events.begin() + 20));
    EXPECT_EQ(got.meta[1].index, 1U);
    EXPECT_EQ(got.meta[1].first_t_ns, 10'000);
    EXPECT_EQ(got.meta[1].last_t_ns, 19'000);
    EXPECT_EQ(windower.pending(), 5U);
    EXPECT_EQ(windower.finish(), 5U);
    EXPECT_EQ(windower.pending(), 0U);
  }
}

TEST(CountWindower, GivenChunkHoldingWholeWindows_WhenPushed_ThenWindowsAreSpansIntoTheChunk) {
  const auto events = ramp(35);
  CountWindower windower(10);
  std::vector<const Event*> starts;
  windower.push(events, [&](const Window& w) { starts.push_back(w.events.data()); });
  ASSERT_EQ(starts.size(), 3U);
  EXPECT_EQ(starts[0], events.data());
  EXPECT_EQ(starts[2], events.data() + 20);
}

TEST(CountWindower, GivenZeroWindowSize_WhenConstructed_ThenThrows) {
  EXPECT_THROW(CountWindower(0), std::invalid_argument);
}

TEST(TimeWindower, GivenAnyChunking_WhenPushed_ThenWindowsFollowTheTimeGrid) {
  // Events every 1 us from t = 3 us; windows of 10 us anchored at the first event.
  std::vector<Event> events = ramp(45);
  for (auto& e : events) e.t_ns += 3'000;
  for (size_t chunk = 1; chunk <= 46; chunk += 3) {
    TimeWindower windower(10);
    Collected got;
    push_chunked(windower, events, chunk, got.callback());
    ASSERT_EQ(got.windows.size(), 4U) << "chunk " << chunk;
    for (size_t k = 0; k < 4; ++k) {
      EXPECT_EQ(got.windows[k], std::vector<Event>(events.begin() + static_cast<ptrdiff_t>(10 * k),
                                                   events.begin() + static_cast<ptrdiff_t>(10 * k + 10)));
      EXPECT_EQ(got.meta[k].index, k);
      EXPECT_EQ(got.meta[k].start_ns, 3'000 + static_cast<int64_t>(k) * 10'000);
      EXPECT_EQ(got.meta[k].end_ns, got.meta[k].start_ns + 10'000);
    }
    EXPECT_EQ(windower.pending(), 5U);
    Collected tail;
    EXPECT_EQ(windower.finish(tail.callback(), true), 5U);
    ASSERT_EQ(tail.windows.size(), 1U);
    EXPECT_EQ(tail.meta[0].first_t_ns, 43'000);
    EXPECT_EQ(tail.meta[0].last_t_ns, 47'000);
  }
}

TEST(TimeWindower, GivenGapInStream_WhenEmitEmpty_ThenEmptyWindowsFillTheGrid) {
  const std::vector<Event> events = {{0, 0, 0, 0}, {5'000, 0, 0, 0}, {35'000, 0, 0, 0},
                                     {41'000, 0, 0, 0}};
  TimeWindower with_empty(10, true);
  Collected a;
  with_empty.push(events, a.callback());
  ASSERT_EQ(a.windows.size(), 4U);  // [0,10) [10,20) [20,30) [30,40)
  EXPECT_EQ(a.windows[0].size(), 2U);
  EXPECT_TRUE(a.windows[1].empty());
  EXPECT_TRUE(a.windows[2].empty());
  EXPECT_EQ(a.meta[2].start_ns, 20'000);
  EXPECT_EQ(a.windows[3].size(), 1U);
  EXPECT_EQ(a.meta[3].index, 3U);

  TimeWindower skip_empty(10);
  Collected b;
  skip_empty.push(events, b.callback());
  ASSERT_EQ(b.windows.size(), 2U);
  EXPECT_EQ(b.meta[1].index, 3U);
  EXPECT_EQ(skip_empty.finish(b.callback()), 1U);  // partial dropped by default
  EXPECT_EQ(b.windows.size(), 2U);
}

TEST(TimeWindower, GivenEventOlderThanCurrentWindow_WhenPushed_ThenKeptInCurrentWindowAndCounted) {
  const std::vector<Event> events = {{0, 0, 0, 0}, {12'000, 1, 0, 0}, {4'000, 2, 0, 0},
                                     {21'000, 3, 0, 0}};
  TimeWindower windower(10);
  Collected got;
  windower.push(events, got.callback());
  ASSERT_EQ(got.windows.size(), 2U);
  EXPECT_EQ(got.windows[1].size(), 2U);
  EXPECT_EQ(got.windows[1][1].x, 2);
  EXPECT_EQ(windower.late_events(), 1U);
}

TEST(TimeWindower, GivenNonPositiveDuration_WhenConstructed_ThenThrowsNamingTheValue) {
  try {
    TimeWindower windower(-3);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("-3"), std::string::npos);
  }
}

}  // namespace
}  // namespace evrace::events
