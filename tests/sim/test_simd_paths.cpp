// The SSE2 loops of the renderer and the event model against their scalar versions: the same
// operations in the same order, so frames and events must agree bit for bit (not approximately).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "evrace/sim/random.hpp"
#include "evrace/sim/renderer.hpp"
#include "evrace/sim/simulator.hpp"

namespace evrace::sim {
namespace {

template <typename T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

Frame render_with(bool simd, int aa_grid, const Scene& scene, const Pose& pose, double t_s) {
  RenderConfig c;
  c.aa_grid = aa_grid;
  c.simd = simd;
  // 233 x 177: odd sizes, so runs and rows end in scalar tails as well.
  Renderer r(PinholeCamera::from_fov(233, 177, 90, 73.7), c);
  Frame f;
  r.render(scene, pose, t_s, f);
  return f;
}

TEST(SimdPaths, GivenPosesAroundGatesWhenRenderedWithAndWithoutSimdThenFramesAreBitIdentical) {
  SceneConfig sc;
  const Scene scene = build_scene(sc, 3);
  const std::vector<Pose> poses = {
      pose_from_ypr({2, 3, 1.5}, 0.3, 0, 0),
      pose_from_ypr({8, 5, 2.0}, 1.7, 0.2, -0.3),
      pose_from_ypr(scene.gates[0].centre + Eigen::Vector3d(-1.2, 0.1, 0.05), 0.0, 0.05, 0.1),
      pose_from_ypr({1, 1, 0.3}, 0.8, -0.4, 0.6)};
  for (const int aa : {1, 3, 4}) {
    for (size_t k = 0; k < poses.size(); ++k) {
      const Frame a = render_with(true, aa, scene, poses[k], 0.01 * static_cast<double>(k));
      const Frame b = render_with(false, aa, scene, poses[k], 0.01 * static_cast<double>(k));
      EXPECT_TRUE(same_bits(a.intensity, b.intensity)) << "aa " << aa << " pose " << k;
      EXPECT_TRUE(same_bits(a.quad, b.quad)) << "aa " << aa << " pose " << k;
      EXPECT_TRUE(same_bits(a.inverse_depth, b.inverse_depth)) << "aa " << aa << " pose " << k;
      EXPECT_EQ(a.gate_drawn, b.gate_drawn) << "aa " << aa << " pose " << k;
      EXPECT_EQ(a.gate_visible, b.gate_visible) << "aa " << aa << " pose " << k;
    }
  }
}

TEST(SimdPaths, GivenNoisyImagesWhenSteppedWithAndWithoutSimdThenEventsAndStatsAreIdentical) {
  // Full model (mismatch, filter, leak, refractory, noise); 61 x 37 = 2257 pixels (a tail of 1).
  constexpr uint32_t w = 61, h = 37;
  EventModelConfig c;
  c.refractory_s = 2e-3;
  EventModelConfig s = c;
  s.simd = false;
  EventModel a(w, h, c, 9), b(w, h, s, 9);
  Rng rng(4);
  std::vector<float> img(w * h);
  for (auto& v : img) v = static_cast<float>(1 + 250 * rng.uniform());
  a.reset(img.data(), 0);
  b.reset(img.data(), 0);
  std::vector<events::Event> ea, eb;
  for (int k = 1; k <= 60; ++k) {
    // Mostly small changes (fast path), some large jumps and dim values (crossings, lin part).
    for (auto& v : img) {
      const double u = rng.uniform();
      v = u < 0.1 ? static_cast<float>(0.5 + 8 * rng.uniform())
                  : static_cast<float>(v * (u < 0.3 ? 1.8 : 1.01));
      v = std::min(v, 1e4f);
    }
    a.step(img.data(), k * 700'000, ea);
    b.step(img.data(), k * 700'000, eb);
    ASSERT_EQ(a.last_max_log_change(), b.last_max_log_change()) << "step " << k;
  }
  ASSERT_GT(ea.size(), 1000u);
  ASSERT_EQ(ea.size(), eb.size());
  for (size_t i = 0; i < ea.size(); ++i) {
    ASSERT_TRUE(ea[i].t_ns == eb[i].t_ns && ea[i].x == eb[i].x && ea[i].y == eb[i].y &&
                ea[i].p == eb[i].p)
        << "event " << i;
  }
  EXPECT_EQ(a.stats().on, b.stats().on);
  EXPECT_EQ(a.stats().off, b.stats().off);
  EXPECT_EQ(a.stats().refractory_lost, b.stats().refractory_lost);
}

TEST(SimdPaths, GivenDefaultSimulatorWhenRunWithAndWithoutSimdThenSameEventsAndBoxes) {
  SimConfig on;
  SimConfig off = on;
  off.render.simd = false;
  off.events.simd = false;
  Simulator a(on), b(off);
  std::vector<events::Event> ea, eb;
  std::vector<events::Box> ba, bb;
  a.run_until(60'000'000, ea, ba);
  b.run_until(60'000'000, eb, bb);
  ASSERT_GT(ea.size(), 1000u);
  ASSERT_EQ(ea.size(), eb.size());
  for (size_t i = 0; i < ea.size(); ++i) {
    ASSERT_TRUE(ea[i].t_ns == eb[i].t_ns && ea[i].x == eb[i].x && ea[i].y == eb[i].y &&
                ea[i].p == eb[i].p)
        << "event " << i;
  }
  ASSERT_EQ(ba.size(), bb.size());
  EXPECT_EQ(a.stats().samples, b.stats().samples);
}

}  // namespace
}  // namespace evrace::sim
