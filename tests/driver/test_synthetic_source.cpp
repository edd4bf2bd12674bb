#include <gtest/gtest.h>

#include <stdexcept>

#include "evrace/driver/synthetic_source.hpp"

namespace evrace::driver {
namespace {

std::vector<events::Event> read_n(EventSource& source, size_t n, size_t chunk) {
  std::vector<events::Event> all;
  std::vector<events::Event> part;
  while (all.size() < n && source.read(part, std::min(chunk, n - all.size()))) {
    all.insert(all.end(), part.begin(), part.end());
  }
  return all;
}

TEST(SyntheticSource, GivenTheSameSeed_WhenReadInDifferentChunks_ThenStreamsAreIdentical) {
  SyntheticConfig config;
  config.seed = 42;
  SyntheticSource a(config);
  SyntheticSource b(config);
  const auto ea = read_n(a, 50'000, 50'000);
  const auto eb = read_n(b, 50'000, 777);
  ASSERT_EQ(ea.size(), 50'000U);
  EXPECT_EQ(ea, eb);
}

TEST(SyntheticSource, GivenADifferentSeed_WhenRead_ThenTheStreamDiffers) {
  SyntheticConfig config;
  config.seed = 1;
  SyntheticSource a(config);
  config.seed = 2;
  SyntheticSource b(config);
  EXPECT_NE(read_n(a, 1000, 1000), read_n(b, 1000, 1000));
}

TEST(SyntheticSource, GivenRewind_WhenReadAgain_ThenTheSameStreamRepeats) {
  SyntheticSource source(SyntheticConfig{});
  const auto first = read_n(source, 5000, 1000);
  source.rewind();
  EXPECT_EQ(read_n(source, 5000, 1000), first);
}

TEST(SyntheticSource, GivenRateAndDuration_WhenReadToTheEnd_ThenCountTimesAndBoundsHold) {
  SyntheticConfig config;
  config.rate_eps = 2e6;
  config.duration_s = 0.05;
  SyntheticSource source(config);
  const auto events = read_n(source, 10'000'000, 4096);
  ASSERT_EQ(events.size(), 100'000U);
  std::vector<events::Event> more;
  EXPECT_FALSE(source.read(more, 10));
  EXPECT_TRUE(more.empty());
  int64_t last = 0;
  uint64_t on = 0;
  for (const events::Event& e : events) {
    ASSERT_GE(e.t_ns, last);
    ASSERT_EQ(e.t_ns % 1000, 0);  // whole microseconds
    ASSERT_LT(e.x, 240);
    ASSERT_LT(e.y, 180);
    last = e.t_ns;
    on += e.p;
  }
  EXPECT_LT(last, 50'000'000);
  EXPECT_GT(last, 49'000'000);
  EXPECT_GT(on, events.size() / 10);      // both polarities occur
  EXPECT_LT(on, events.size() * 9 / 10);
}

TEST(SyntheticSource, GivenTheGate_WhenEventsAreBinned_ThenTheyConcentrateOnTheFrame) {
  SyntheticConfig config;
  config.noise_fraction = 0.05;
  SyntheticSource source(config);
  const auto events = read_n(source, 20'000, 20'000);  // 13 ms: the gate barely moves
  const GatePose pose = gate_pose(config, 0.0);
  size_t near_frame = 0;
  for (const events::Event& e : events) {
    const double dx = std::abs(e.x - pose.cx);
    const double dy = std::abs(e.y - pose.cy);
    const double d = std::max(dx, dy);  // square "radius"
    if (d <= pose.half_size + 3 && d >= 0.75 * pose.half_size - 3) {
      ++near_frame;
    }
  }
  EXPECT_GT(near_frame, events.size() * 8 / 10);
}

TEST(SyntheticSource, GivenOutOfRangeConfig_WhenConstructed_ThenTheErrorNamesTheField) {
  SyntheticConfig config;
  config.rate_eps = 10.0;
  try {
    SyntheticSource s(config);
    FAIL() << "expected invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("rate_eps 10"), std::string::npos) << e.what();
  }
  config = SyntheticConfig{};
  config.noise_fraction = 1.5;
  EXPECT_THROW(SyntheticSource{config}, std::invalid_argument);
}

}  // namespace
}  // namespace evrace::driver
