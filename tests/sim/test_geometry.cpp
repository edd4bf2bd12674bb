#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "evrace/sim/camera.hpp"
#include "evrace/sim/pose.hpp"

namespace evrace::sim {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(PinholeCamera, GivenNinetyDegreeFovWhenBuiltThenFocalIsHalfWidth) {
  const PinholeCamera c = PinholeCamera::from_fov(240, 180, 90, 2 * std::atan(90.0 / 120) * 180 / kPi);
  EXPECT_NEAR(c.fx, 120.0, 1e-9);
  EXPECT_NEAR(c.fy, 120.0, 1e-9);
  EXPECT_DOUBLE_EQ(c.cx, 120.0);
  EXPECT_DOUBLE_EQ(c.cy, 90.0);
}

TEST(PinholeCamera, GivenDavisLensFovWhenBuiltThenFocalsMatchTangents) {
  const PinholeCamera c = PinholeCamera::from_fov(240, 180, 60, 50);
  EXPECT_NEAR(c.fx, 120.0 / std::tan(30 * kPi / 180), 1e-9);  // 207.85 px
  EXPECT_NEAR(c.fy, 90.0 / std::tan(25 * kPi / 180), 1e-9);   // 193.01 px
}

TEST(PinholeCamera, GivenBadFovWhenBuiltThenErrorNamesTheValue) {
  try {
    PinholeCamera::from_fov(240, 180, 190, 50);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("hfov_deg 190"), std::string::npos) << e.what();
  }
}

TEST(PinholeCamera, GivenPointsWhenProjectedThenHandComputedPixels) {
  const PinholeCamera c = PinholeCamera::from_fov(240, 180, 90, 2 * std::atan(0.75) * 180 / kPi);
  const auto centre = c.project({0, 0, 1});
  ASSERT_TRUE(centre);
  EXPECT_NEAR(centre->x(), 120, 1e-9);
  EXPECT_NEAR(centre->y(), 90, 1e-9);
  const auto p = c.project({1, -0.5, 2});  // right and up
  ASSERT_TRUE(p);
  EXPECT_NEAR(p->x(), 120 + 120 * 0.5, 1e-9);
  EXPECT_NEAR(p->y(), 90 - 120 * 0.25, 1e-9);
  EXPECT_FALSE(c.project({0, 0, -1}));
  EXPECT_FALSE(c.project({0, 0, 0.01}));  // inside the near plane
}

TEST(CameraPose, GivenLevelBodyWhenWorldPointsMappedThenFramesAgree) {
  // Body at (1, 2, 1.5) yaw 0: forward = world +x, left = +y, up = +z.
  const CameraPose cam = camera_pose(pose_from_ypr({1, 2, 1.5}, 0, 0, 0), 0);
  const Eigen::Vector3d fwd = cam.to_camera({6, 2, 1.5});
  EXPECT_NEAR((fwd - Eigen::Vector3d(0, 0, 5)).norm(), 0, 1e-12);
  const Eigen::Vector3d left = cam.to_camera({6, 3, 1.5});
  EXPECT_NEAR(left.x(), -1, 1e-12);  // camera x is right
  const Eigen::Vector3d up = cam.to_camera({6, 2, 2.5});
  EXPECT_NEAR(up.y(), -1, 1e-12);  // camera y is down
}

TEST(CameraPose, GivenYawNinetyDegreesWhenMappedThenForwardIsWorldY) {
  const CameraPose cam = camera_pose(pose_from_ypr({0, 0, 0}, kPi / 2, 0, 0), 0);
  const Eigen::Vector3d p = cam.to_camera({0, 4, 0});
  EXPECT_NEAR((p - Eigen::Vector3d(0, 0, 4)).norm(), 0, 1e-12);
}

TEST(CameraPose, GivenUptiltWhenMappedThenAPointAboveTheAxisIsOnIt) {
  const double tilt = 30 * kPi / 180;
  const CameraPose cam = camera_pose(pose_from_ypr({0, 0, 0}, 0, 0, 0), tilt);
  const Eigen::Vector3d p = cam.to_camera({std::cos(tilt), 0, std::sin(tilt)});
  EXPECT_NEAR((p - Eigen::Vector3d(0, 0, 1)).norm(), 0, 1e-12);
}

TEST(Pose, GivenPositivePitchWhenAppliedThenTheNoseGoesDown) {
  const Eigen::Matrix3d r = rotation_from_ypr(0, 0.3, 0);
  EXPECT_LT((r * Eigen::Vector3d::UnitX()).z(), 0);
}

}  // namespace
}  // namespace evrace::sim
