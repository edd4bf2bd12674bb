#include <gtest/gtest.h>

#include <cmath>

#include "evrace/sim/labels.hpp"

namespace evrace::sim {
namespace {

PinholeCamera square_camera() {
  return PinholeCamera::from_fov(240, 180, 90, 2 * std::atan(0.75) * 180 / 3.14159265358979);
}

Scene gates_only(std::vector<Gate> gates) {
  Scene s;
  s.gates = std::move(gates);
  return s;
}

Gate gate_at(double x, double y, double z, double yaw) {
  Gate g;
  g.centre = {x, y, z};
  g.yaw = yaw;
  return g;
}

const LabelConfig kLabels{};

TEST(Labels, GivenGateFiveMetresAheadWhenLabelledThenBoxIsTheOuterFrameProjection) {
  const CameraPose cam = camera_pose(pose_from_ypr({0, 0, 2}, 0, 0, 0), 0);
  const auto boxes = label_gates(gates_only({gate_at(5, 0, 2, 0)}), square_camera(), cam, nullptr,
                                 1234, kLabels);
  ASSERT_EQ(boxes.size(), 1u);
  // Half side 0.95 m at 5 m: 0.95 / 5 * 120 = 22.8 px.
  EXPECT_NEAR(boxes[0].x, 120 - 22.8, 1e-4);
  EXPECT_NEAR(boxes[0].y, 90 - 22.8, 1e-4);
  EXPECT_NEAR(boxes[0].w, 45.6, 1e-4);
  EXPECT_NEAR(boxes[0].h, 45.6, 1e-4);
  EXPECT_EQ(boxes[0].t_us, 1234u);
  EXPECT_EQ(boxes[0].class_id, 0u);
  EXPECT_EQ(boxes[0].track_id, 0u);
}

TEST(Labels, GivenGateAcrossTheImageBorderWhenLabelledThenBoxIsClipped) {
  // Gate centre 5 m left at 5 m ahead (24 px per metre there): x from 120 - 5.95 * 24 < 0,
  // clipped to 0, to 120 - 4.05 * 24 = 22.8 px.
  const CameraPose cam = camera_pose(pose_from_ypr({0, 0, 2}, 0, 0, 0), 0);
  const auto boxes = label_gates(gates_only({gate_at(5, 5, 2, 0)}), square_camera(), cam, nullptr,
                                 0, kLabels);
  ASSERT_EQ(boxes.size(), 1u);
  EXPECT_NEAR(boxes[0].x, 0, 1e-6);
  EXPECT_NEAR(boxes[0].w, 120 - 4.05 * 24, 1e-4);
}

TEST(Labels, GivenGateBehindTheCameraWhenLabelledThenNoBox) {
  const CameraPose cam = camera_pose(pose_from_ypr({0, 0, 2}, 0, 0, 0), 0);
  EXPECT_TRUE(label_gates(gates_only({gate_at(-5, 0, 2, 0)}), square_camera(), cam, nullptr, 0,
                          kLabels)
                  .empty());
}

TEST(Labels, GivenGatePartlyBehindTheCameraWhenLabelledThenVisiblePartClippedAtNearPlane) {
  // Gate plane y = 0.5 (yaw 90 deg: its bars run along x), spanning x in [-0.95, 0.95]: the half
  // with x > near is in front. Far corner x = 0.95: u = 120 - 0.5 / 0.95 * 120 = 56.842 px; the
  // near-plane corners map far left (clipped to 0) and far above/below (clipped to 0..180).
  const CameraPose cam = camera_pose(pose_from_ypr({0, 0, 2}, 0, 0, 0), 0);
  const auto boxes = label_gates(gates_only({gate_at(0, 0.5, 2, 1.5707963267948966)}),
                                 square_camera(), cam, nullptr, 0, kLabels);
  ASSERT_EQ(boxes.size(), 1u);
  EXPECT_NEAR(boxes[0].x, 0, 1e-6);
  EXPECT_NEAR(boxes[0].y, 0, 1e-6);
  EXPECT_NEAR(boxes[0].w, 120 - 0.5 / 0.95 * 120, 1e-3);
  EXPECT_NEAR(boxes[0].h, 180, 1e-6);
}

TEST(Labels, GivenFarGateWhenSmallerThanTheMinimumThenNoBox) {
  const CameraPose cam = camera_pose(pose_from_ypr({0, 0, 2}, 0, 0, 0), 0);
  // 1.9 m at 100 m: 2.28 px < 4 px.
  EXPECT_TRUE(label_gates(gates_only({gate_at(100, 0, 2, 0)}), square_camera(), cam, nullptr, 0,
                          kLabels)
                  .empty());
  LabelConfig loose;
  loose.min_box_px = 2;
  EXPECT_EQ(label_gates(gates_only({gate_at(100, 0, 2, 0)}), square_camera(), cam, nullptr, 0, loose)
                .size(),
            1u);
}

TEST(Labels, GivenGateHiddenBehindAnotherWhenLabelledWithTheRenderThenOnlyTheFrontOne) {
  // Gate B 0.15 m behind gate A: B's frame projects onto A's frame except a thin inner ring
  // seen through A's opening. A at 4 m spans 0.75/4 = 0.1875 .. 0.2375 (tangent of the view
  // angle); B at 4.15 m spans 0.1807 .. 0.2289, visible below 0.1875 only: a ring of under one
  // pixel (0.0068 * 120 px), at most 13 % of B's frame area, well below the 30 % threshold.
  const Scene s = make_scene(Room{}, Lights{}, {gate_at(5, 5, 2, 0), gate_at(5.15, 5, 2, 0)});
  const PinholeCamera camera = square_camera();
  const Pose pose = pose_from_ypr({1, 5, 2}, 0, 0, 0);
  Renderer r(camera, RenderConfig{});
  Frame f;
  r.render(s, pose, 0, f);
  const CameraPose cam = camera_pose(pose, 0);
  EXPECT_EQ(label_gates(s, camera, cam, nullptr, 0, kLabels).size(), 2u);
  const auto boxes = label_gates(s, camera, cam, &f, 0, kLabels);
  ASSERT_EQ(boxes.size(), 1u);
  EXPECT_EQ(boxes[0].track_id, 0u);
  const double fraction = static_cast<double>(f.gate_visible[1]) / f.gate_drawn[1];
  EXPECT_GT(fraction, 0.0);
  EXPECT_LT(fraction, 0.14);
}

}  // namespace
}  // namespace evrace::sim
