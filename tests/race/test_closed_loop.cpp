// The lockstep race (race_runner.hpp): one gate, the oracle detector: the drone takes off and
// passes the gate, the same way on every run; the timed detector's latency and skipping.
#include <gtest/gtest.h>

#include "evrace/flightsim/track.hpp"
#include "evrace/planner/gate_map.hpp"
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

TEST(MapAided, GivenTheCommittedPaperMap_WhenComparedWithTheTrack_ThenTheyAgree) {
  const planner::GateMap file = planner::load_gate_map(EVRACE_GATE_MAPS_DIR "/paper.yaml");
  const planner::GateMap track = track_gate_map(flightsim::paper_track());
  ASSERT_EQ(file.gates.size(), track.gates.size());
  for (size_t i = 0; i < file.gates.size(); ++i) {
    EXPECT_NEAR(file.gates[i].north, track.gates[i].north, 1e-3) << i;
    EXPECT_NEAR(file.gates[i].east, track.gates[i].east, 1e-3) << i;
    EXPECT_NEAR(file.gates[i].down, track.gates[i].down, 1e-3) << i;
    EXPECT_NEAR(planner::wrap_angle(file.gates[i].yaw - track.gates[i].yaw), 0, 1e-3) << i;
  }
}

TEST(MapAided, GivenATurnBackThroughTheGateJustPassed_WhenMapAided_ThenTheLapIsFlownWhereReactiveCrashes) {
  // random:11 at 1 m/s: past gate 1 the reactive planner takes gate 1 itself, seen from behind,
  // and flies into its frame; the map rejects that box, steers around the frame, and the lap
  // is flown (docs/PERFORMANCE.md, bench race).
  RaceConfig c;
  c.track = flightsim::random_track(11);
  c.time_limit_s = 60;
  OracleGates a, b;
  const RaceResult reactive = run_race(c, a);
  EXPECT_EQ(reactive.end, RaceEnd::Crashed) << reactive.reason;
  c.gate_map = true;
  const RaceResult mapped = run_race(c, b);
  EXPECT_EQ(mapped.end, RaceEnd::Finished) << mapped.reason;
  EXPECT_EQ(mapped.gates_in_order, 4);
  EXPECT_GT(mapped.planner.map_rejected_boxes, 0u);
  EXPECT_GT(mapped.planner.detour_windows, 0u);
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
