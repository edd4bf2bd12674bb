// The referee (gate passages and crashes from the true path), the tracks, the pose history.
#include <gtest/gtest.h>

#include <cmath>

#include "evrace/flightsim/flight_camera.hpp"
#include "evrace/flightsim/referee.hpp"
#include "evrace/flightsim/track.hpp"

namespace evrace::flightsim {
namespace {

Track one_gate() {
  Track t;
  t.name = "one";
  sim::Gate g;
  g.centre = {8, 5, 1.5};
  g.yaw = 0;  // passed along +x
  t.gates = {g};
  t.start = {4, 5, 0};
  return t;
}

// Straight flight along +x at height z and lateral offset y, from x0 to x1 in 1 cm steps.
void fly_x(Referee& r, double y, double z, double x0, double x1) {
  const double step = x1 > x0 ? 0.01 : -0.01;
  for (double x = x0; (step > 0 ? x < x1 : x > x1); x += step) {
    r.update(x, {x, y, z}, {x + step, y, z}, true);
  }
}

TEST(Referee, GivenAPathThroughTheOpening_WhenCrossing_ThenPassedInOrderAndFinished) {
  Referee r(one_gate(), {});
  fly_x(r, 5.3, 1.6, 6, 9);
  ASSERT_EQ(r.crossings().size(), 1u);
  EXPECT_TRUE(r.crossings()[0].in_order);
  EXPECT_NEAR(r.crossings()[0].offset_u, 0.3, 1e-9);  // along the bars: +y for a gate facing +x
  EXPECT_EQ(r.outcome(), RaceOutcome::Finished);
  EXPECT_EQ(r.laps_done(), 1);
}

TEST(Referee, GivenAPathOnTheFrameOrALeg_WhenCrossing_ThenCrashed) {
  Referee frame(one_gate(), {});
  fly_x(frame, 5.0, 1.5 + 0.6, 6, 9);  // 0.6 m up: inside the inner 0.75 m but not with r 0.25
  EXPECT_EQ(frame.outcome(), RaceOutcome::Crashed);
  EXPECT_NE(frame.crash_reason().find("frame"), std::string::npos) << frame.crash_reason();
  Referee leg(one_gate(), {});
  fly_x(leg, 5.0 + 0.9, 0.2, 6, 9);  // under the frame, at the post
  EXPECT_EQ(leg.outcome(), RaceOutcome::Crashed);
  EXPECT_NE(leg.crash_reason().find("leg"), std::string::npos) << leg.crash_reason();
  Referee beside(one_gate(), {});
  fly_x(beside, 7.0, 1.5, 6, 9);  // 2 m to the side: no crossing of the gate
  EXPECT_EQ(beside.outcome(), RaceOutcome::Flying);
  EXPECT_TRUE(beside.crossings().empty());
}

TEST(Referee, GivenTheWrongDirection_WhenCrossing_ThenRecordedButNotInOrder) {
  Referee r(one_gate(), {});
  fly_x(r, 5.0, 1.5, 9, 6);
  ASSERT_EQ(r.crossings().size(), 1u);
  EXPECT_FALSE(r.crossings()[0].forward);
  EXPECT_FALSE(r.crossings()[0].in_order);
  EXPECT_EQ(r.gates_in_order(), 0);
}

TEST(Referee, GivenWallsFloorAndLaps_WhenFlying_ThenCrashOrLapCounted) {
  Referee wall(one_gate(), {});
  wall.update(1, {15.5, 5, 1}, {15.8, 5, 1}, true);  // within 0.25 m of the 16 m wall
  EXPECT_EQ(wall.outcome(), RaceOutcome::Crashed);
  Referee floor(one_gate(), {});
  floor.update(1, {4, 5, 0.1}, {4, 5, 0}, false);  // landing is allowed
  EXPECT_EQ(floor.outcome(), RaceOutcome::Flying);
  floor.update(2, {4, 5, 0.1}, {4, 5, 0}, true);
  EXPECT_EQ(floor.outcome(), RaceOutcome::Crashed);
  RefereeParams two;
  two.laps = 2;
  Referee laps(one_gate(), two);
  fly_x(laps, 5.0, 1.5, 6, 9);
  EXPECT_EQ(laps.outcome(), RaceOutcome::Flying);
  fly_x(laps, 5.0, 1.5, 6, 9);  // (teleported back: the referee only sees crossings)
  EXPECT_EQ(laps.outcome(), RaceOutcome::Finished);
  EXPECT_EQ(laps.gates_in_order(), 2);
}

TEST(Track, GivenThePaperTrack_WhenBuilt_ThenGatesFacePreviousAndTheStartFacesGate0) {
  const Track t = paper_track();
  ASSERT_EQ(t.gates.size(), 4u);
  for (size_t g = 0; g < 4; ++g) {
    const Eigen::Vector3d d = t.gates[g].centre - t.gates[(g + 3) % 4].centre;
    EXPECT_NEAR(std::remainder(t.gates[g].yaw - std::atan2(d.y(), d.x()), 2 * M_PI), 0, 1e-12);
  }
  const Eigen::Vector3d to_gate = t.gates[0].centre - t.start;
  EXPECT_NEAR(std::remainder(std::atan2(to_gate.y(), to_gate.x()) - t.start_yaw, 2 * M_PI), 0, 1e-9);
  EXPECT_EQ(t.start.z(), 0.0);
  EXPECT_NO_THROW(sim::make_scene(t.room, {}, t.gates));  // the gates fit in the room
}

TEST(Track, GivenASeed_WhenRandom_ThenReproducible_AndBadNamesAreErrors) {
  const Track a = track_by_name("random:7"), b = random_track(7);
  ASSERT_EQ(a.gates.size(), 4u);
  for (size_t g = 0; g < 4; ++g) EXPECT_EQ(a.gates[g].centre, b.gates[g].centre);
  EXPECT_NE(random_track(8).gates[0].centre, a.gates[0].centre);
  EXPECT_EQ(track_by_name("random:3:6").gates.size(), 6u);
  EXPECT_THROW(track_by_name("randm:3"), std::invalid_argument);
  EXPECT_THROW(track_by_name("random:x"), std::invalid_argument);
  EXPECT_THROW(random_track(1, 0), std::invalid_argument);
}

TEST(PoseHistory, GivenTwoPoses_WhenAskedBetween_ThenInterpolated_AndTimeMustIncrease) {
  PoseHistory h;
  h.add(0.0, sim::pose_from_ypr({0, 0, 1}, 0.0, 0, 0));
  h.add(1.0, sim::pose_from_ypr({2, 0, 1}, 1.0, 0, 0));
  const sim::Pose mid = h.pose_at(0.25);
  EXPECT_NEAR(mid.position.x(), 0.5, 1e-12);
  EXPECT_NEAR(std::atan2(mid.rotation(1, 0), mid.rotation(0, 0)), 0.25, 1e-9);
  EXPECT_NEAR(h.pose_at(5.0).position.x(), 2.0, 1e-12);   // held after the last
  EXPECT_NEAR(h.pose_at(-1.0).position.x(), 0.0, 1e-12);  // and before the first
  EXPECT_THROW(h.add(1.0, sim::Pose{}), std::invalid_argument);
}

}  // namespace
}  // namespace evrace::flightsim
