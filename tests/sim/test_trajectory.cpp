#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "evrace/sim/trajectory.hpp"

namespace evrace::sim {
namespace {

double yaw_of(const Pose& p) {
  const Eigen::Vector3d f = p.rotation * Eigen::Vector3d::UnitX();
  return std::atan2(f.y(), f.x());
}

TEST(Trajectory, GivenSpinRateWhenSampledThenYawGrowsAtThatRateInPlace) {
  const SpinInPlace spin({3, 4, 1.5}, 0.0, 2.0);
  const Pose p = spin.pose_at(0.5);
  EXPECT_NEAR(yaw_of(p), 1.0, 1e-12);
  EXPECT_EQ(p.position, Eigen::Vector3d(3, 4, 1.5));
}

TEST(Trajectory, GivenExternalPoseWhenSetThenReturnedWhateverTheTime) {
  ExternalPose ext(pose_from_ypr({1, 1, 1}, 0, 0, 0));
  ext.set(pose_from_ypr({2, 3, 4}, 0.5, 0, 0));
  EXPECT_EQ(ext.pose_at(99).position, Eigen::Vector3d(2, 3, 4));
  EXPECT_NEAR(yaw_of(ext.pose_at(0)), 0.5, 1e-12);
}

TEST(Trajectory, GivenSeedWhenRandomPathBuiltThenSmoothReproducibleAndVaried) {
  const Room room;
  RandomPathConfig cfg;
  cfg.duration_s = 20;
  const KeyframePath a = random_path(room, cfg, 5);
  const KeyframePath b = random_path(room, cfg, 5);
  const KeyframePath c = random_path(room, cfg, 6);
  EXPECT_GE(a.duration_s(), 20);
  double vmin = 1e9, vmax = 0;
  for (double t = 0; t < 20; t += 0.01) {
    const Pose p = a.pose_at(t), q = a.pose_at(t + 0.001);
    EXPECT_EQ(p.position, b.pose_at(t).position);
    const double v = (q.position - p.position).norm() / 0.001;
    vmin = std::min(vmin, v);
    vmax = std::max(vmax, v);
    ASSERT_LT(v, 3 * cfg.speed_max_mps) << "t " << t;  // smooth: no jumps
    ASSERT_GT(p.position.z(), 0.0);
    ASSERT_LT(p.position.z(), room.height_m);
  }
  EXPECT_GT(vmax, 2 * vmin + 0.5);  // speed varies
  EXPECT_NE(a.pose_at(3).position, c.pose_at(3).position);
}

TEST(Trajectory, GivenGatesWhenRaceLineBuiltThenItPassesEachCentreLookingThroughAndLoops) {
  std::vector<Gate> gates(3);
  gates[0].centre = {4, 3, 2};
  gates[0].yaw = 0;
  gates[1].centre = {10, 5, 1.8};
  gates[1].yaw = 1.5;
  gates[2].centre = {5, 8, 2.2};
  gates[2].yaw = 3.0;
  const KeyframePath line = race_line(gates, 3.0);
  for (size_t g = 0; g < 3; ++g) {
    const Keyframe& k = line.keyframes()[3 * g + 1];  // approach, centre, exit
    const Pose p = line.pose_at(k.t_s);
    EXPECT_NEAR((p.position - gates[g].centre).norm(), 0, 1e-9);
    // Flying from approach to exit: heading along the gate normal.
    EXPECT_NEAR(std::remainder(yaw_of(p) - gates[g].yaw, 2 * std::numbers::pi), 0, 1e-9);
  }
  const double lap = line.duration_s();
  const Pose start = line.pose_at(0.2), next = line.pose_at(lap + 0.2);
  EXPECT_NEAR((start.position - next.position).norm(), 0, 1e-9);
  EXPECT_NEAR((start.rotation - next.rotation).norm(), 0, 1e-9);
  // Continuous across the lap boundary.
  EXPECT_LT((line.pose_at(lap - 1e-4).position - line.pose_at(lap + 1e-4).position).norm(), 1e-2);
}

}  // namespace
}  // namespace evrace::sim
