// The lockstep race (race_runner.hpp): one gate, the oracle detector: the drone takes off and
// passes the gate, the same way on every run; the timed detector's latency and skipping.
#include <gtest/gtest.h>

#include "evrace/race/race_runner.hpp"

namespace evrace::race {
namespace {

flightsim::Track one_gate_track() {
  flightsim::Track t;
  t.name = "one-gate";
  sim::Gate g;
  g.centre = {8.0, 5.3, 1.7};  // a little to the left of and above the start line
  g.yaw = 0;
  t.gates = {g};
  t.start = {4.5, 5.0, 0};
  t.start_yaw = 0;
  return t;
}

RaceConfig one_gate_config() {
  RaceConfig c;
  c.track = one_gate_track();
  c.time_limit_s = 20;
  return c;
}

TEST(ClosedLoop, GivenOneGateAndTheOracle_WhenRaced_ThenTheGateIsPassedInOrder) {
  OracleGates oracle;
  const RaceResult r = run_race(one_gate_config(), oracle);
  EXPECT_EQ(r.end, RaceEnd::Finished) << r.reason;
  EXPECT_EQ(r.gates_in_order, 1);
  ASSERT_EQ(r.crossings.size(), 1u);
  EXPECT_LT(std::abs(r.crossings[0].offset_u), 0.5);  // steered into the opening
  EXPECT_LT(std::abs(r.crossings[0].offset_v), 0.5);
  EXPECT_GT(r.windows_with_target, 10u);
  EXPECT_EQ(r.px4.denied_commands, 0u);
  EXPECT_EQ(r.px4.offboard_losses, 0u);
}

TEST(ClosedLoop, GivenTheSameConfiguration_WhenRacedTwice_ThenTheSameFlightBitForBit) {
  OracleGates a, b;
  RaceConfig c = one_gate_config();
  c.time_limit_s = 6;
  const RaceResult x = run_race(c, a), y = run_race(c, b);
  ASSERT_EQ(x.path.size(), y.path.size());
  for (size_t i = 0; i < x.path.size(); ++i) {
    ASSERT_EQ(x.path[i].position, y.path[i].position) << i;
  }
  EXPECT_EQ(x.events, y.events);
  EXPECT_EQ(x.decisions.size(), y.decisions.size());
}

TEST(ClosedLoop, GivenNoGateSeen_WhenRaced_ThenTheFailsafeSearchesAndNothingIsPassed) {
  // The gate behind the start: the oracle never sees it; the controller searches (yaws).
  RaceConfig c = one_gate_config();
  c.track.start = {11.0, 5.0, 0};
  c.time_limit_s = 8;
  OracleGates oracle;
  const RaceResult r = run_race(c, oracle);
  EXPECT_NE(r.end, RaceEnd::Finished);
  EXPECT_EQ(r.gates_in_order, 0);
  bool searched = false;
  for (const PathSample& s : r.path) searched |= s.mode == controller::Mode::Search;
  EXPECT_TRUE(searched);
}

class CountingSource : public GateSource {
 public:
  std::vector<planner::GateBox> detect(const detector::WindowJob& w) override {
    ran.push_back(w.index);
    return {};
  }
  std::string name() const override { return "counting"; }
  std::vector<uint64_t> ran;
};

TEST(TimedDetector, GivenWindowsFasterThanItsLatency_WhenAdvanced_ThenLatestFirstAndSkipsCounted) {
  CountingSource source;
  TimedDetector d(source, {0.010});
  auto window = [](uint64_t index, int64_t last_ms) {
    detector::WindowJob j;
    j.index = index;
    j.last_t_ns = last_ms * 1'000'000;
    return j;
  };
  d.window_completed(window(0, 0));
  auto out = d.advance(0);
  EXPECT_TRUE(out.empty());  // running until 10 ms
  d.window_completed(window(1, 2));
  d.window_completed(window(2, 4));  // replaces 1
  out = d.advance(10'000'000);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].delivered_ns, 10'000'000);
  out = d.advance(20'000'000);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].window_last_ns, 4'000'000);
  EXPECT_EQ(out[0].delivered_ns, 20'000'000);  // started when the detector was free
  EXPECT_EQ(source.ran, (std::vector<uint64_t>{0, 2}));
  EXPECT_EQ(d.windows_skipped(), 1u);
}

}  // namespace
}  // namespace evrace::race
