#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "evrace/sim/scene.hpp"

namespace evrace::sim {
namespace {

TEST(Scene, GivenOneGateWhenBuiltThenRoomQuadsThenFourFrameBarsAndTwoLegs) {
  Gate g;
  g.centre = {5, 5, 2};
  const Scene s = make_scene(Room{}, Lights{}, {g});
  ASSERT_EQ(s.quads.size(), 6u + 6u);
  int frame = 0;
  double area = 0;
  for (const Quad& q : s.quads) {
    if (q.gate == 0) {
      ++frame;
      area += q.edge_u.cross(q.edge_v).norm();
    }
  }
  EXPECT_EQ(frame, 4);
  EXPECT_NEAR(area, 1.9 * 1.9 - 1.5 * 1.5, 1e-9);  // the frame, opening excluded, no overlap
}

TEST(Scene, GivenGateOutsideTheRoomWhenBuiltThenErrorNamesTheGate) {
  Gate g;
  g.centre = {0.5, 5, 2};
  try {
    make_scene(Room{}, Lights{}, {Gate{}, g});
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("gate 0"), std::string::npos) << e.what();
  }
}

TEST(Scene, GivenOuterCornersWhenComputedThenSquareOfOuterSide) {
  Gate g;
  g.centre = {3, 4, 2};
  g.yaw = 0;  // normal +x: the frame spans y and z
  const auto c = g.outer_corners();
  ASSERT_EQ(c.size(), 4u);
  EXPECT_NEAR((c[0] - Eigen::Vector3d(3, 3.05, 1.05)).norm(), 0, 1e-12);
  EXPECT_NEAR((c[2] - Eigen::Vector3d(3, 4.95, 2.95)).norm(), 0, 1e-12);
}

TEST(GateLayout, GivenSeedWhenLaidOutThenSpacedInsideMarginsAndReproducible) {
  const Room room;
  GateLayoutConfig cfg;
  cfg.count = 5;
  const auto a = random_gate_layout(room, cfg, 7);
  const auto b = random_gate_layout(room, cfg, 7);
  const auto c = random_gate_layout(room, cfg, 8);
  ASSERT_EQ(a.size(), 5u);
  bool differs = false;
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].centre, b[i].centre);
    differs = differs || a[i].centre != c[i].centre;
    EXPECT_GE(a[i].centre.x(), cfg.wall_margin_m);
    EXPECT_LE(a[i].centre.y(), room.width_m - cfg.wall_margin_m);
    EXPECT_GE(a[i].centre.z(), cfg.centre_height_min_m);
    EXPECT_LE(a[i].centre.z(), cfg.centre_height_max_m);
    for (size_t j = 0; j < i; ++j) {
      EXPECT_GE((a[i].centre - a[j].centre).head<2>().norm(), cfg.min_spacing_m);
    }
  }
  EXPECT_TRUE(differs);
  EXPECT_NO_THROW(make_scene(room, Lights{}, a));
}

TEST(GateLayout, GivenTooManyGatesWhenLaidOutThenClearError) {
  Room room;
  room.length_m = 5;
  room.width_m = 5;
  GateLayoutConfig cfg;
  cfg.count = 20;
  EXPECT_THROW(random_gate_layout(room, cfg, 1), std::invalid_argument);
}

TEST(GateLayout, GivenMovedVariantWhenAppliedThenShiftedWithinBound) {
  const Room room;
  GateLayoutConfig cfg;
  const auto a = random_gate_layout(room, cfg, 3);
  const auto m = move_gates(a, room, cfg, 0.8, 0.3, 4);
  ASSERT_EQ(m.size(), a.size());
  bool moved = false;
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_LE((m[i].centre - a[i].centre).norm(), 0.8 + 1e-12);
    EXPECT_LE(std::abs(m[i].yaw - a[i].yaw), 0.3 + 1e-12);
    moved = moved || (m[i].centre - a[i].centre).norm() > 1e-3;
  }
  EXPECT_TRUE(moved);
}

TEST(Lights, GivenFlickerWhenEvaluatedThenModulatedAroundTheLevel) {
  Lights l;
  l.level = 0.5;
  l.flicker_hz = 100;
  l.flicker_depth = 0.2;
  EXPECT_NEAR(l.factor(0.0), 0.5, 1e-12);
  EXPECT_NEAR(l.factor(0.0025), 0.6, 1e-12);  // quarter period: sin = 1
  EXPECT_NEAR(l.factor(0.0075), 0.4, 1e-12);
}

}  // namespace
}  // namespace evrace::sim
