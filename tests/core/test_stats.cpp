#include <gtest/gtest.h>

#include <algorithm>
#include <numeric>
#include <vector>

#include "evrace/core/diagnostics.hpp"
#include "evrace/core/latest_slot.hpp"
#include "evrace/core/stats.hpp"

using namespace evrace::core;

namespace {
constexpr std::int64_t kMs = 1'000'000;
}

TEST(Stats, GivenOneToHundred_WhenTakingNearestRankPercentiles_ThenExactValues) {
  std::vector<double> v(100);
  std::iota(v.begin(), v.end(), 1.0);
  EXPECT_EQ(percentile_nearest_rank(v, 50), 50);
  EXPECT_EQ(percentile_nearest_rank(v, 90), 90);
  EXPECT_EQ(percentile_nearest_rank(v, 99), 99);
  EXPECT_EQ(percentile_nearest_rank(v, 100), 100);
  EXPECT_EQ(percentile_nearest_rank(v, 0), 1);
  EXPECT_EQ(percentile_nearest_rank({}, 50), 0);
  EXPECT_EQ(percentile_nearest_rank({7.0}, 99), 7);
  // 10 samples: p99 is the largest, p50 the 5th.
  std::vector<double> ten{1, 2, 3, 4, 5, 6, 7, 8, 9, 10};
  EXPECT_EQ(percentile_nearest_rank(ten, 99), 10);
  EXPECT_EQ(percentile_nearest_rank(ten, 50), 5);
  EXPECT_EQ(percentile_nearest_rank(ten, 51), 6);
}

TEST(Stats, GivenKnownLatenciesInShuffledOrder_WhenTaken_ThenRatePercentilesAndMaxAreExact) {
  RateLatencyStats stats(1000, 0);
  std::vector<int> order(100);
  std::iota(order.begin(), order.end(), 1);
  std::reverse(order.begin(), order.end());
  std::rotate(order.begin(), order.begin() + 37, order.end());
  for (int ms : order) stats.record(ms * kMs, 1000);
  const StatsSnapshot s = stats.take(2'000 * kMs);  // 2 s window
  EXPECT_EQ(s.window_count, 100u);
  EXPECT_DOUBLE_EQ(s.window_s, 2.0);
  EXPECT_DOUBLE_EQ(s.rate_hz, 50.0);
  EXPECT_DOUBLE_EQ(s.items_per_s, 50'000.0);
  EXPECT_DOUBLE_EQ(s.latency_p50_ms, 50.0);
  EXPECT_DOUBLE_EQ(s.latency_p90_ms, 90.0);
  EXPECT_DOUBLE_EQ(s.latency_p99_ms, 99.0);
  EXPECT_DOUBLE_EQ(s.latency_max_ms, 100.0);
  EXPECT_EQ(s.latency_samples, 100u);
}

TEST(Stats, GivenTwoWindows_WhenTaken_ThenWindowResetsAndTotalsAccumulate) {
  RateLatencyStats stats(16, 0);
  stats.record(5 * kMs);
  stats.record_count(3);
  stats.add_drop("decode", 2);
  StatsSnapshot a = stats.take(1000 * kMs);
  EXPECT_EQ(a.window_count, 2u);
  EXPECT_EQ(a.window_drops, 2u);
  stats.add_drop("decode");
  stats.add_drop("gap", 4);
  StatsSnapshot b = stats.take(1500 * kMs);
  EXPECT_EQ(b.window_count, 0u);
  EXPECT_DOUBLE_EQ(b.window_s, 0.5);
  EXPECT_EQ(b.rate_hz, 0);
  EXPECT_EQ(b.latency_samples, 0u);
  EXPECT_EQ(b.latency_max_ms, 0);
  EXPECT_EQ(b.total_count, 2u);
  EXPECT_EQ(b.total_items, 4u);
  EXPECT_EQ(b.window_drops, 5u);
  EXPECT_EQ(b.drops.at("decode"), 3u);
  EXPECT_EQ(b.drops.at("gap"), 4u);
}

TEST(Stats, GivenMoreLatenciesThanCapacity_WhenTaken_ThenPercentilesUseTheNewestButMaxIsExact) {
  RateLatencyStats stats(10, 0);
  stats.record(1000 * kMs);  // oldest, overwritten in the reservoir
  for (int i = 1; i <= 10; ++i) stats.record(i * kMs);
  const StatsSnapshot s = stats.take(1000 * kMs);
  EXPECT_EQ(s.latency_samples, 10u);
  EXPECT_DOUBLE_EQ(s.latency_p99_ms, 10.0);
  EXPECT_DOUBLE_EQ(s.latency_max_ms, 1000.0);
  EXPECT_EQ(s.window_count, 11u);
}

TEST(Health, GivenThresholds_WhenEvaluated_ThenWorstLevelWinsAndMessageNamesIt) {
  StatsSnapshot s;
  s.rate_hz = 900;
  s.latency_p99_ms = 1.5;
  HealthThresholds t;
  t.min_rate_hz_warn = 950;
  t.min_rate_hz_error = 500;
  t.latency_p99_ms_warn = 1.0;
  t.latency_p99_ms_error = 2.0;
  EXPECT_EQ(evaluate_health(s, t).level, DiagnosticLevel::warn);
  s.latency_p99_ms = 2.5;
  const Health h = evaluate_health(s, t);
  EXPECT_EQ(h.level, DiagnosticLevel::error);
  EXPECT_EQ(h.message, "latency p99 2.500 ms > 2 ms; rate 900.00 Hz < 950 Hz");
  StatsSnapshot ok;
  ok.rate_hz = 1000;
  EXPECT_EQ(evaluate_health(ok, t).level, DiagnosticLevel::ok);
  EXPECT_EQ(evaluate_health(ok, t).message, "OK");
  ok.window_drops = 1;  // default drops_warn = 1
  EXPECT_EQ(evaluate_health(ok, t).level, DiagnosticLevel::warn);
}

TEST(Health, GivenSnapshot_WhenMadeIntoStatus_ThenKeyValuesCarryTheNumbers) {
  RateLatencyStats stats(100, 0);
  for (int i = 1; i <= 100; ++i) stats.record(i * kMs / 10);  // 0.1 .. 10 ms
  stats.add_drop("decode", 3);
  const auto st = make_status("driver: events", "cam0", stats.take(1000 * kMs), HealthThresholds{});
  EXPECT_EQ(st.level(), 1);  // 3 drops >= 1
  EXPECT_EQ(st.name(), "driver: events");
  EXPECT_EQ(st.hardware_id(), "cam0");
  std::map<std::string, std::string> kv;
  for (const auto& v : st.values()) kv[v.key()] = v.value();
  EXPECT_EQ(kv.at("rate_hz"), "100.00");
  EXPECT_EQ(kv.at("latency_p50_ms"), "5.000");
  EXPECT_EQ(kv.at("latency_p99_ms"), "9.900");
  EXPECT_EQ(kv.at("latency_max_ms"), "10.000");
  EXPECT_EQ(kv.at("drops_decode"), "3");
  EXPECT_EQ(kv.at("drops_window"), "3");
  EXPECT_EQ(kv.at("count_total"), "100");
}

TEST(LatestSlot, GivenTwoPutsBeforeTake_WhenTaken_ThenNewestWinsAndOneOverwriteCounted) {
  LatestSlot<int> slot;
  EXPECT_FALSE(slot.take().has_value());
  slot.put(1);
  slot.put(2);
  auto v = slot.take();
  ASSERT_TRUE(v.has_value());
  EXPECT_EQ(*v, 2);
  EXPECT_FALSE(slot.take().has_value());
  EXPECT_EQ(slot.overwritten(), 1u);
}
