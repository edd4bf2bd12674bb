#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "event_test_support.hpp"

namespace evrace::sim {
namespace {

using test::ideal_config;
using test::uniform_image;

constexpr uint32_t kW = 100, kH = 100;
constexpr size_t kN = kW * kH;

// Static scene at `level` for duration_s, sampled at 100 Hz.
std::vector<events::Event> run_static(EventModel& m, double level, double duration_s) {
  auto image = uniform_image(kN, level);
  m.reset(image.data(), 0);
  std::vector<events::Event> out;
  const auto end = static_cast<int64_t>(duration_s * 1e9);
  for (int64_t t = 10'000'000; t <= end; t += 10'000'000) m.step(image.data(), t, out);
  return out;
}

TEST(EventNoise, GivenLeakRateThenStaticSceneGivesOnEventsAtThatRate) {
  EventModelConfig c = ideal_config();
  c.leak_rate_hz = 0.2;
  c.leak_rate_sigma = 0.1;
  EventModel m(kW, kH, c, 3);
  const auto ev = run_static(m, 150, 5.0);
  const double expected = 0.2 * kN * 5.0;  // 10,000
  EXPECT_NEAR(static_cast<double>(ev.size()), expected, 0.04 * expected);
  for (const auto& e : ev) ASSERT_EQ(e.p, 1);
}

TEST(EventNoise, GivenShotNoiseThenRateNominalInBrightAndHigherInDimLight) {
  EventModelConfig c = ideal_config();
  c.shot_noise_rate_hz = 1.0;
  c.shot_bright_dn = 100;
  c.shot_dim_gain_max = 20;
  EventModel bright(kW, kH, c, 4);
  const auto eb = run_static(bright, 150, 2.0);
  const double expected = 1.0 * kN * 2.0;  // 20,000, Poisson sd 141
  EXPECT_NEAR(static_cast<double>(eb.size()), expected, 0.03 * expected);
  const auto on = std::count_if(eb.begin(), eb.end(), [](const events::Event& e) { return e.p == 1; });
  EXPECT_NEAR(static_cast<double>(on) / static_cast<double>(eb.size()), 0.5, 0.02);

  EventModel dim(kW, kH, c, 4);
  const auto ed = run_static(dim, 10, 2.0);  // gain 100 / 10 = 10
  EXPECT_NEAR(static_cast<double>(ed.size()), 10 * expected, 0.03 * 10 * expected);
  EXPECT_EQ(dim.stats().shot, ed.size());
}

TEST(EventNoise, GivenHotPixelsThenTheyFireOnlyThereAtTheirRate) {
  EventModelConfig c = ideal_config();
  c.hot_pixel_fraction = 0.01;  // 100 pixels
  c.hot_pixel_rate_hz = 20;
  EventModel m(kW, kH, c, 5);
  const auto ev = run_static(m, 150, 2.0);
  std::set<uint32_t> where;
  for (const auto& e : ev) where.insert(static_cast<uint32_t>(e.y) * kW + e.x);
  EXPECT_EQ(where.size(), 100u);
  EXPECT_NEAR(static_cast<double>(ev.size()), 100 * 20 * 2.0, 0.06 * 4000);
}

TEST(EventNoise, GivenBusLimitThenEventsBeyondTheRateAreDroppedAndCounted) {
  EventModelConfig c = ideal_config();
  c.max_event_rate_eps = 1e6;
  c.rate_bucket_s = 1e-3;
  EventModel m(kW, kH, c, 6);
  auto image = uniform_image(kN, 20);
  m.reset(image.data(), 0);
  image = uniform_image(kN, 20 * std::exp(2.6));  // 10 thresholds: 100,000 events in 1 ms
  std::vector<events::Event> out;
  m.step(image.data(), 1'000'000, out);
  // Bucket 1,000 events + 1e6/s * 1 ms = at most 2,000 pass.
  EXPECT_LE(out.size(), 2001u);
  EXPECT_GE(out.size(), 1000u);
  EXPECT_EQ(out.size() + m.stats().dropped_rate, 10 * kN);
}

// The event model's output order: time, then row, column and polarity.
bool by_time_row_column_polarity(const events::Event& a, const events::Event& b) {
  if (a.t_ns != b.t_ns) return a.t_ns < b.t_ns;
  if (a.y != b.y) return a.y < b.y;
  if (a.x != b.x) return a.x < b.x;
  return a.p < b.p;
}

TEST(EventNoise, GivenEverySourceOfNoiseThenOutputIsTimeOrderedAndSeedDeterministic) {
  EventModelConfig c;  // defaults: mismatch, refractory, low-pass, leak, shot, hot pixels
  c.shot_noise_rate_hz = 2;
  auto run = [&](uint64_t seed) {
    EventModel m(kW, kH, c, seed);
    auto image = uniform_image(kN, 80);
    m.reset(image.data(), 0);
    std::vector<events::Event> out;
    for (int k = 1; k <= 50; ++k) {
      for (size_t i = 0; i < kN; ++i) {
        image[i] = static_cast<float>(80 + 60 * std::sin(0.05 * static_cast<double>(i % kW) + 0.3 * k));
      }
      m.step(image.data(), k * 1'000'000, out);
    }
    return out;
  };
  const auto a = run(11);
  const auto b = run(11);
  const auto other = run(12);
  ASSERT_GT(a.size(), 1000u);
  EXPECT_TRUE(a == b);
  EXPECT_FALSE(a == other);
  EXPECT_TRUE(std::is_sorted(a.begin(), a.end(), by_time_row_column_polarity));
}

TEST(EventNoise, GivenAStepOverASecondThenItsEventsAreStillFullyOrdered) {
  // Steps up to 2^30 ns sort packed keys; longer ones take the field-by-field comparison.
  EventModelConfig c;
  c.shot_noise_rate_hz = 5;
  c.hot_pixel_fraction = 0.05;
  EventModel m(kW, kH, c, 3);
  auto image = uniform_image(kN, 80);
  m.reset(image.data(), 0);
  std::vector<events::Event> out;
  m.step(image.data(), 500'000'000, out);    // packed keys
  const size_t first = out.size();
  m.step(image.data(), 2'500'000'000, out);  // 2 s: the comparison
  ASSERT_GT(first, 100u);
  ASSERT_GT(out.size() - first, 100u);
  EXPECT_TRUE(std::is_sorted(out.begin(), out.end(), by_time_row_column_polarity));
  EXPECT_GT(out.back().t_ns, 1'600'000'000);
}

}  // namespace
}  // namespace evrace::sim
