// The map-aided planner (gate_map.hpp and RacePlanner::set_map/on_pose): the geometry, the map
// file, and the planner's use of the map on scripted poses and boxes.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <vector>

#include "evrace/planner/gate_map.hpp"
#include "evrace/planner/race_planner.hpp"

namespace evrace::planner {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr int64_t kMs = 1'000'000;

MappedGate gate_at(double north, double east, double yaw) {
  MappedGate g;
  g.north = north;
  g.east = east;
  g.down = -1.5;
  g.yaw = yaw;
  return g;
}

MapPose pose_at(double north, double east, double yaw = 0) { return {north, east, -1.5, yaw}; }

TEST(GateMap, BearingIsFromTheHeadingAndPositiveToTheRight) {
  EXPECT_NEAR(bearing_to(gate_at(5, 0, 0), pose_at(0, 0, 0)), 0, 1e-12);
  EXPECT_NEAR(bearing_to(gate_at(0, 5, 0), pose_at(0, 0, 0)), kPi / 2, 1e-12);   // east: right
  EXPECT_NEAR(bearing_to(gate_at(5, 0, 0), pose_at(0, 0, kPi / 2)), -kPi / 2, 1e-12);  // facing east
  EXPECT_NEAR(std::abs(bearing_to(gate_at(-5, 0, 0), pose_at(0, 0, 0))), kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(3 * kPi), kPi, 1e-12);
  EXPECT_NEAR(wrap_angle(-kPi / 2 - 2 * kPi), -kPi / 2, 1e-12);
}

TEST(GateMap, BoxBearingFromThePinholeModel) {
  const double hfov = 60 * kPi / 180;
  EXPECT_NEAR(box_bearing(120, 240, hfov), 0, 1e-12);
  EXPECT_NEAR(box_bearing(240, 240, hfov), hfov / 2, 1e-12);
  EXPECT_NEAR(box_bearing(0, 240, hfov), -hfov / 2, 1e-12);
}

TEST(GateMap, CrossedOnlyThroughTheOpeningAlongItsNormal) {
  const MappedGate g = gate_at(5, 0, 0);  // passed northward
  EXPECT_TRUE(crossed(g, pose_at(4.9, 0.2), pose_at(5.1, 0.2), 0));
  EXPECT_FALSE(crossed(g, pose_at(5.1, 0.2), pose_at(4.9, 0.2), 0));  // backwards
  EXPECT_FALSE(crossed(g, pose_at(4.9, 1.0), pose_at(5.1, 1.0), 0));  // beside the 1.5 m opening
  EXPECT_TRUE(crossed(g, pose_at(4.9, 1.0), pose_at(5.1, 1.0), 0.5));  // within the margin
  EXPECT_FALSE(crossed(g, pose_at(4.0, 0), pose_at(4.9, 0), 0));      // not there yet
  MapPose high = pose_at(5.1, 0);
  high.down = -4.0;  // crosses the plane 1.25 m above the centre
  EXPECT_FALSE(crossed(g, pose_at(4.9, 0), high, 0));
}

TEST(GateMap, FileRoundTripsAndBadFilesNameTheGateAndKey) {
  GateMap map;
  map.gates = {gate_at(3, 1.5, kPi / 2), gate_at(-2, 4, -kPi / 4)};
  const auto dir = std::filesystem::temp_directory_path() / "evrace_test_gate_map";
  std::filesystem::create_directories(dir);
  const auto path = (dir / "map.yaml").string();
  std::ofstream(path) << gate_map_yaml(map);
  const GateMap back = load_gate_map(path);
  ASSERT_EQ(back.gates.size(), 2u);
  EXPECT_NEAR(back.gates[0].east, 1.5, 1e-9);
  EXPECT_NEAR(back.gates[1].yaw, -kPi / 4, 1e-4);

  auto error_of = [&](const std::string& text) {
    std::ofstream(path) << text;
    try {
      load_gate_map(path);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of("gates:\n  - {north: 1, east: 2, down: 0, yaw_deg: 0, colour: 3}\n").find("gate 0: unknown key 'colour'"),
            std::string::npos);
  EXPECT_NE(error_of("gates:\n  - {north: 1, east: x, down: 0, yaw_deg: 0}\n").find("east = 'x' is not a number"),
            std::string::npos);
  EXPECT_NE(error_of("gates:\n  - {north: 1, east: 2, down: 0}\n").find("missing key 'yaw_deg'"), std::string::npos);
  EXPECT_NE(error_of("gates:\n  - {north: 1, east: 2, down: 0, yaw_deg: 0, inner_m: -1}\n").find("inner_m = -1"),
            std::string::npos);
  EXPECT_NE(error_of("gates: []\n").find("no gates"), std::string::npos);
  EXPECT_NE(error_of("[1, 2]\n").find("no 'gates' list"), std::string::npos);
  EXPECT_NE(error_of("gates:\n  - {north: 1, east: 2, down: 0, yaw_deg: 0}\n").find("no error"), std::string::npos);
  std::filesystem::remove_all(dir);
  try {
    load_gate_map((dir / "absent.yaml").string());
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("absent.yaml: cannot read"), std::string::npos);
  }
}

// A two-gate track: gate 0 5 m north of the start, gate 1 5 m east of it, passed eastward.
RacePlanner mapped_planner() {
  PlannerParams p;
  p.gate_count = 2;
  RacePlanner planner(p);
  GateMap map;
  map.gates = {gate_at(5, 0, 0), gate_at(5, 5, kPi / 2)};
  planner.set_map(map);
  return planner;
}

// The box of a 1.9 m gate (1.5 m opening, 0.2 m bars) at distance d and bearing b [rad], as the
// default 240 x 180 camera (60 x 50 deg) sees it.
GateBox gate_box(double d, double b = 0) {
  const double fx = 120 / std::tan(30 * kPi / 180), fy = 90 / std::tan(25 * kPi / 180);
  const double h = fy * 1.9 / d;
  return {120 + fx * std::tan(b), 90, h * std::cos(b), h, 0.9};
}

TEST(MapAidedPlanner, NoTargetBeforeThePoseAndOnlyWhereTheMapPutsTheNextGate) {
  RacePlanner p = mapped_planner();
  int64_t t = 0;
  const std::vector<GateBox> boxes = {gate_box(5), gate_box(3, 0.35)};  // gate 0 ahead; a larger one 20 deg right
  for (int i = 0; i < 5; ++i, t += 30 * kMs) EXPECT_EQ(p.on_window(t, boxes).state, TargetState::Searching);
  p.on_pose(pose_at(0, 0));
  TargetDecision d;
  for (int i = 0; i < 3; ++i, t += 30 * kMs) d = p.on_window(t, boxes);
  ASSERT_EQ(d.state, TargetState::Tracking);
  EXPECT_NEAR(d.target->cx, 120, 1e-9);  // not the larger box: the paper's rule would take it
  ASSERT_TRUE(d.next_gate_bearing);
  EXPECT_NEAR(*d.next_gate_bearing, 0, 1e-12);
  EXPECT_GE(p.counters().map_rejected_boxes, 5u);

  RacePlanner reactive(PlannerParams{});
  int64_t t2 = 0;
  for (int i = 0; i < 3; ++i, t2 += 30 * kMs) d = reactive.on_window(t2, boxes);
  EXPECT_GT(d.target->cx, 150);
  EXPECT_FALSE(d.next_gate_bearing);
}

TEST(MapAidedPlanner, ABoxTooLargeForTheMapsDistanceIsNotTheNextGate) {
  RacePlanner p = mapped_planner();
  p.on_pose(pose_at(0, 0));
  int64_t t = 0;
  const std::vector<GateBox> passed_gate_from_behind = {{120, 90, 240, 180, 0.9}};  // fills the view
  TargetDecision d;
  for (int i = 0; i < 5; ++i, t += 30 * kMs) d = p.on_window(t, passed_gate_from_behind);
  EXPECT_EQ(d.state, TargetState::Searching);
  const std::vector<GateBox> far_too_small = {gate_box(25)};
  for (int i = 0; i < 5; ++i, t += 30 * kMs) d = p.on_window(t, far_too_small);
  EXPECT_EQ(d.state, TargetState::Searching);
}

TEST(MapAidedPlanner, PassedOnCrossingTheMappedGateNotAHoldLater) {
  RacePlanner p = mapped_planner();
  int64_t t = 0;
  p.on_pose(pose_at(0, 0));
  TargetDecision d;
  for (int i = 0; i < 3; ++i, t += 30 * kMs) d = p.on_window(t, std::vector<GateBox>{gate_box(5)});
  ASSERT_EQ(d.state, TargetState::Tracking);
  // Fly north through gate 0 (target still in view: no hold), 0.5 m beyond its plane.
  for (double n = 0.2; n <= 5.3; n += 0.2) {
    p.on_pose(pose_at(n, 0.1));
    d = p.on_window(t += 30 * kMs, std::vector<GateBox>{gate_box(std::max(5.0 - n, 0.6))});
    EXPECT_NE(d.state, TargetState::Passed) << n;
  }
  p.on_pose(pose_at(5.6, 0.1));
  d = p.on_window(t += 30 * kMs, {});
  EXPECT_EQ(d.state, TargetState::Passed);
  EXPECT_EQ(d.gate_index, 1u);
  EXPECT_EQ(p.counters().map_passages, 1u);
  // Gate 1 is 5 m east, on this side of gate 0's plane: the bearing says turn right.
  ASSERT_TRUE(d.next_gate_bearing);
  EXPECT_GT(*d.next_gate_bearing, 1.4);
}

TEST(MapAidedPlanner, AHoldRunningOutFarFromTheMappedGateIsNoPassage) {
  // On the floor 5 m before gate 0, a close false box (it fits the map's bearing and, for the
  // detector's sizes, nearly its height) is taken, then vanishes: no gate is passed.
  PlannerParams params;
  params.gate_count = 2;
  params.map_size_ratio = 3;  // let the false box through the size check
  RacePlanner p(params);
  GateMap map;
  map.gates = {gate_at(5, 0, 0), gate_at(5, 5, kPi / 2)};
  p.set_map(map);
  p.on_pose(pose_at(0, 0));
  int64_t t = 0;
  TargetDecision d;
  const std::vector<GateBox> close_false = {{120, 90, 150, 150, 0.6}};
  for (int i = 0; i < 3; ++i, t += 30 * kMs) d = p.on_window(t, close_false);
  ASSERT_EQ(d.state, TargetState::Tracking);
  for (int i = 0; i < 60; ++i, t += 30 * kMs) d = p.on_window(t, {});  // 1.8 s: past the 1 s hold
  EXPECT_EQ(d.gates_passed, 0u);
  EXPECT_EQ(d.gate_index, 0u);
  EXPECT_EQ(p.counters().map_refused_passages, 1u);
  EXPECT_EQ(p.counters().passages, 0u);
}

TEST(MapAidedPlanner, ACloseGateStillAheadStaysHeldPastTheHoldUntilItsPlaneIsCrossed) {
  RacePlanner p = mapped_planner();
  p.on_pose(pose_at(3.5, 0));
  int64_t t = 0;
  TargetDecision d;
  const std::vector<GateBox> close_gate = {gate_box(1.5)};
  for (int i = 0; i < 3; ++i, t += 30 * kMs) d = p.on_window(t, close_gate);
  ASSERT_EQ(d.state, TargetState::Tracking);
  // Out of view, and slow: 2 s (past the 1 s hold) creeping from 4.0 m to 4.9 m north, still
  // before gate 0's plane at 5 m.
  for (int i = 0; i < 66; ++i, t += 30 * kMs) {
    p.on_pose(pose_at(4.0 + 0.9 * i / 65.0, 0));
    d = p.on_window(t, {});
    ASSERT_EQ(d.state, TargetState::Holding) << i;
  }
  p.on_pose(pose_at(5.6, 0));  // through, 0.5 m beyond
  d = p.on_window(t, {});
  EXPECT_EQ(d.state, TargetState::Passed);
  EXPECT_EQ(p.counters().map_passages, 1u);
}

TEST(MapAidedPlanner, AJumpOfThePoseIsNotAPassage) {
  RacePlanner p = mapped_planner();
  p.on_pose(pose_at(0, 0));
  p.on_pose(pose_at(8, 0));  // an estimator reset across gate 0's plane
  EXPECT_EQ(p.on_window(0, {}).state, TargetState::Searching);
  EXPECT_EQ(p.counters().map_passages, 0u);
}

TEST(MapAidedPlanner, AroundThePassedGatesFrameWhenTheNextGateIsBackThroughIt) {
  PlannerParams params;
  params.gate_count = 2;
  RacePlanner p(params);
  GateMap map;
  map.gates = {gate_at(5, 0, 0), gate_at(2, 0.3, kPi)};  // gate 1 back south, nearly behind gate 0
  p.set_map(map);
  p.on_pose(pose_at(4.8, 0));
  p.on_pose(pose_at(5.6, 0));  // through gate 0
  TargetDecision d = p.on_window(0, {});
  ASSERT_EQ(d.state, TargetState::Passed);
  p.on_pose(pose_at(5.6, 0, kPi));  // turned around: gate 1 straight through gate 0's frame
  const std::vector<GateBox> gate1 = {gate_box(3.6)};
  for (int i = 1; i <= 5; ++i) d = p.on_window(i * 30 * kMs, gate1);
  EXPECT_EQ(d.state, TargetState::Searching);  // no target while the frame is in the way
  EXPECT_EQ(p.counters().detour_windows, 5u);
  ASSERT_TRUE(d.next_gate_bearing);
  EXPECT_GT(std::abs(*d.next_gate_bearing), 0.3);  // toward the waypoint beside the frame, not the gate
  // Around the frame (east of it, back on the entry side): the way is clear, gate 1 is taken.
  p.on_pose(pose_at(4.7, 1.8, kPi));
  p.on_pose(pose_at(4.6, 1.8, -2.6));
  for (int i = 6; i <= 8; ++i) d = p.on_window(i * 30 * kMs, std::vector<GateBox>{gate_box(3.2, 0)});
  EXPECT_EQ(p.counters().detour_windows, 5u);
  EXPECT_EQ(d.state, TargetState::Tracking);
}

TEST(MapAidedPlanner, AMapOfTheWrongSizeOrWithBadValuesIsRefused) {
  PlannerParams params;
  params.gate_count = 3;
  RacePlanner p(params);
  GateMap two;
  two.gates = {gate_at(5, 0, 0), gate_at(5, 5, 0)};
  EXPECT_THROW(p.set_map(two), std::invalid_argument);
  GateMap bad;
  bad.gates = {gate_at(5, 0, 0), gate_at(NAN, 5, 0), gate_at(1, 1, 0)};
  EXPECT_THROW(p.set_map(bad), std::invalid_argument);
  EXPECT_THROW(p.set_map(GateMap{}), std::invalid_argument);
  params.map_bearing_tol_deg = -1;
  EXPECT_THROW(RacePlanner{params}, std::invalid_argument);
}

}  // namespace
}  // namespace evrace::planner
