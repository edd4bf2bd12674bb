#include <gtest/gtest.h>

#include <cmath>
#include <algorithm>
#include <vector>

#include "evrace/sim/renderer.hpp"

namespace evrace::sim {
namespace {

PinholeCamera square_camera() {
  return PinholeCamera::from_fov(240, 180, 90, 2 * std::atan(0.75) * 180 / 3.14159265358979);
}

Scene one_gate_scene(double level = 1.0) {
  Gate g;
  g.centre = {6, 5, 2};
  g.yaw = 0;
  Lights lights;
  lights.level = level;
  return make_scene(Room{}, lights, {g});
}

TEST(Renderer, GivenPosesWhenVisibilityOnlyThenIdsDepthsAndGateCountsEqualTheFullRender) {
  Renderer r(square_camera(), RenderConfig{});
  const Scene s = one_gate_scene();
  for (const Pose& pose : {pose_from_ypr({2, 5, 2}, 0, 0, 0), pose_from_ypr({4.5, 4.6, 1.8}, 0.3, 0.1, 0.2),
                           pose_from_ypr({2, 3, 1.2}, 0.4, 0.1, -0.05)}) {
    Frame full, vis;
    r.render(s, pose, 0, full);
    r.render_visibility(s, pose, 0, vis);
    EXPECT_EQ(vis.quad, full.quad);
    EXPECT_EQ(vis.inverse_depth, full.inverse_depth);
    EXPECT_EQ(vis.max_inverse_depth, full.max_inverse_depth);
    ASSERT_EQ(full.gate_visible.size(), 1u);
    EXPECT_GT(full.gate_visible[0], 0);
    EXPECT_EQ(vis.gate_drawn, full.gate_drawn);
    EXPECT_EQ(vis.gate_visible, full.gate_visible);
  }
}

TEST(Renderer, GivenCameraInsideTheRoomWhenRenderedThenEveryPixelSeesASurface) {
  Renderer r(square_camera(), RenderConfig{});
  Frame f;
  const Scene s = one_gate_scene();
  r.render(s, pose_from_ypr({2, 3, 1.2}, 0.4, 0.1, -0.05), 0, f);
  ASSERT_EQ(f.intensity.size(), 240u * 180u);
  for (size_t i = 0; i < f.intensity.size(); ++i) {
    ASSERT_GE(f.quad[i], 0) << "pixel " << i;
    ASSERT_TRUE(std::isfinite(f.intensity[i]) && f.intensity[i] > 0) << "pixel " << i;
  }
}

TEST(Renderer, GivenGateAheadWhenRenderedThenFrameAndOpeningLandWhereProjected) {
  Renderer r(square_camera(), RenderConfig{});
  Frame f;
  const Scene s = one_gate_scene();
  // Camera 4 m in front of the gate, level with its centre: the opening spans +-0.75/4*120 px.
  r.render(s, pose_from_ypr({2, 5, 2}, 0, 0, 0), 0, f);
  auto gate_at = [&](int x, int y) {
    const int q = f.quad[static_cast<size_t>(y) * 240 + static_cast<size_t>(x)];
    return q < 0 ? -2 : s.quads[static_cast<size_t>(q)].gate;
  };
  EXPECT_EQ(gate_at(120, 90), -1);       // through the opening: the far wall
  EXPECT_EQ(gate_at(120, 90 - 25), 0);   // top bar: 22.5..28.5 px above the centre
  EXPECT_EQ(gate_at(120 + 25, 90), 0);   // right post
  EXPECT_EQ(gate_at(120, 90 - 32), -1);  // above the frame
  // Frame area in pixels: (1.9^2 - 1.5^2) m^2 * (120 / 4)^2 px^2/m^2 = 1224 px.
  ASSERT_EQ(f.gate_drawn.size(), 1u);
  EXPECT_NEAR(f.gate_drawn[0], 1224, 60);
  EXPECT_EQ(f.gate_visible[0], f.gate_drawn[0]);
}

TEST(Renderer, GivenHalfTheLightWhenRenderedThenHalfTheIntensity) {
  Renderer r(square_camera(), RenderConfig{});
  Frame full, half;
  const Pose p = pose_from_ypr({3, 4, 1.5}, 0.2, 0, 0);
  r.render(one_gate_scene(1.0), p, 0, full);
  r.render(one_gate_scene(0.5), p, 0, half);
  for (size_t i = 0; i < full.intensity.size(); i += 97) {
    EXPECT_NEAR(half.intensity[i], 0.5f * full.intensity[i], 1e-4f * full.intensity[i]);
  }
}

// An edge sliding over a pixel by 0.05 px per step must change the pixel in many small steps
// (coverage), not jump from one surface to the other (no anti-aliasing). Returns the largest
// single-step change divided by the whole range of the pixel's values.
double largest_step_share(int aa_grid) {
  RenderConfig cfg;
  cfg.aa_grid = aa_grid;
  Renderer r(square_camera(), cfg);
  Scene s = one_gate_scene();
  s.textures[static_cast<size_t>(s.quads[6].texture)] = Texture{1.0, 0.9, 0.9, 0.0, 1.0};  // plain
  Frame f;
  std::vector<float> values;
  // The gate's right outer edge is at 120 + 0.95 / 4 * 120 = 148.5 px; sliding the camera left
  // moves it right, across pixel 149 (149..150) between shifts of 0.5 and 1.5 px.
  for (int k = 0; k <= 40; ++k) {
    const double shift_px = 0.05 * k;
    r.render(s, pose_from_ypr({2, 5 + shift_px * 4.0 / 120.0, 2.1}, 0, 0, 0), 0, f);
    values.push_back(f.intensity[90 * 240 + 149]);
  }
  float lo = values[0], hi = values[0], jump = 0;
  for (size_t k = 1; k < values.size(); ++k) {
    lo = std::min(lo, values[k]);
    hi = std::max(hi, values[k]);
    jump = std::max(jump, std::fabs(values[k] - values[k - 1]));
  }
  return jump / (hi - lo);
}

TEST(Renderer, GivenSubPixelMotionWhenAntiAliasedThenTheEdgePixelChangesGradually) {
  EXPECT_GT(largest_step_share(1), 0.6);
  EXPECT_LT(largest_step_share(4), 0.15);
}

TEST(Texture, GivenFootprintWhenSampledThenBoxFiltered) {
  const Texture t{0.5, 0.2, 0.8, 0.0, 1.0};
  EXPECT_FLOAT_EQ(t.sample(0.25, 0.25, 0, 0), 0.2f);   // cell (0, 0): a
  EXPECT_FLOAT_EQ(t.sample(0.75, 0.25, 0, 0), 0.8f);   // cell (1, 0): b
  EXPECT_FLOAT_EQ(t.sample(0.75, 0.75, 0, 0), 0.2f);   // cell (1, 1): a
  EXPECT_NEAR(t.sample(0.5, 0.25, 0.2, 0), 0.5f, 1e-6);  // straddling the edge: the mean
  EXPECT_NEAR(t.sample(0.3, 1.7, 10, 10), 0.5f, 1e-6);   // far away: the average
}

}  // namespace
}  // namespace evrace::sim
