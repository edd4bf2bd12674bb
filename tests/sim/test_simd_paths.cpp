// The 4-lane (SSE2) and 8-lane (AVX2) loops of the renderer and the event model against their
// scalar versions: the same operations in the same order, so frames and events must agree bit for
// bit (not approximately). The 8-lane loops run where the CPU has AVX2 (this project's CI does).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "evrace/sim/random.hpp"
#include "evrace/sim/renderer.hpp"
#include "evrace/sim/simd.hpp"
#include "evrace/sim/simulator.hpp"

namespace evrace::sim {
namespace {

template <typename T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0;
}

// The vector widths this CPU runs (4, and 8 with AVX2).
std::vector<int> vector_widths() {
  std::vector<int> w;
  for (const int lanes : {4, 8}) {
    if (lanes <= widest_simd_lanes()) w.push_back(lanes);
  }
  return w;
}

Frame render_with(int lanes, int aa_grid, const Scene& scene, const Pose& pose, double t_s) {
  RenderConfig c;
  c.aa_grid = aa_grid;
  c.simd_lanes = lanes;
  // 233 x 177: odd sizes, so runs and rows end in scalar tails as well.
  Renderer r(PinholeCamera::from_fov(233, 177, 90, 73.7), c);
  Frame f;
  r.render(scene, pose, t_s, f);
  return f;
}

std::string fmt_case(int lanes, int aa, size_t pose) {
  return "lanes " + std::to_string(lanes) + " aa " + std::to_string(aa) + " pose " +
         std::to_string(pose);
}

TEST(SimdPaths, GivenPosesAroundGatesWhenRenderedWithAndWithoutSimdThenFramesAreBitIdentical) {
  SceneConfig sc;
  const Scene scene = build_scene(sc, 3);
  const std::vector<Pose> poses = {
      pose_from_ypr({2, 3, 1.5}, 0.3, 0, 0),
      pose_from_ypr({8, 5, 2.0}, 1.7, 0.2, -0.3),
      pose_from_ypr(scene.gates[0].centre + Eigen::Vector3d(-1.2, 0.1, 0.05), 0.0, 0.05, 0.1),
      pose_from_ypr({1, 1, 0.3}, 0.8, -0.4, 0.6)};
  ASSERT_FALSE(vector_widths().empty());
  for (const int lanes : vector_widths()) {
    for (const int aa : {1, 3, 4}) {
      for (size_t k = 0; k < poses.size(); ++k) {
        const double t = 0.01 * static_cast<double>(k);
        const Frame a = render_with(lanes, aa, scene, poses[k], t);
        const Frame b = render_with(1, aa, scene, poses[k], t);
        const std::string at = fmt_case(lanes, aa, k);
        EXPECT_TRUE(same_bits(a.intensity, b.intensity)) << at;
        EXPECT_TRUE(same_bits(a.quad, b.quad)) << at;
        EXPECT_TRUE(same_bits(a.inverse_depth, b.inverse_depth)) << at;
        EXPECT_EQ(a.gate_drawn, b.gate_drawn) << at;
        EXPECT_EQ(a.gate_visible, b.gate_visible) << at;
      }
    }
  }
}

bool same_events(const std::vector<events::Event>& a, const std::vector<events::Event>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i].t_ns != b[i].t_ns || a[i].x != b[i].x || a[i].y != b[i].y || a[i].p != b[i].p) {
      return false;
    }
  }
  return true;
}

TEST(SimdPaths, GivenNoisyImagesWhenSteppedWithAndWithoutSimdThenEventsAndStatsAreIdentical) {
  // Full model (mismatch, filter, leak, refractory, noise); 61 x 37 = 2257 pixels (a tail of 1
  // at 4 lanes, 1 at 8).
  constexpr uint32_t w = 61, h = 37;
  for (const int lanes : vector_widths()) {
    EventModelConfig c;
    c.refractory_s = 2e-3;
    c.simd_lanes = lanes;
    EventModelConfig s = c;
    s.simd_lanes = 1;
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
      ASSERT_EQ(a.last_max_log_change(), b.last_max_log_change()) << "lanes " << lanes << " step " << k;
    }
    ASSERT_GT(ea.size(), 1000u);
    EXPECT_TRUE(same_events(ea, eb)) << "lanes " << lanes;
    EXPECT_EQ(a.stats().on, b.stats().on);
    EXPECT_EQ(a.stats().off, b.stats().off);
    EXPECT_EQ(a.stats().refractory_lost, b.stats().refractory_lost);
  }
}

TEST(SimdPaths, GivenDefaultSimulatorWhenRunWithAndWithoutSimdThenSameEventsAndBoxes) {
  SimConfig off;
  off.render.simd_lanes = 1;
  off.events.simd_lanes = 1;
  Simulator b(off);
  std::vector<events::Event> eb;
  std::vector<events::Box> bb;
  b.run_until(60'000'000, eb, bb);
  ASSERT_GT(eb.size(), 1000u);
  for (const int lanes : vector_widths()) {
    SimConfig on;
    on.render.simd_lanes = lanes;
    on.events.simd_lanes = lanes;
    Simulator a(on);
    std::vector<events::Event> ea;
    std::vector<events::Box> ba;
    a.run_until(60'000'000, ea, ba);
    EXPECT_TRUE(same_events(ea, eb)) << "lanes " << lanes;
    ASSERT_EQ(ba.size(), bb.size());
    EXPECT_EQ(a.stats().samples, b.stats().samples);
  }
}

TEST(SimdPaths, GivenAnUnknownOrUnavailableWidthThenTheConfigIsRefusedNamingIt) {
  RenderConfig r;
  r.simd_lanes = 3;
  try {
    Renderer bad(PinholeCamera::from_fov(64, 48, 90, 73.7), r);
    FAIL() << "lanes 3 accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("render simd_lanes = 3"), std::string::npos) << e.what();
  }
  EventModelConfig c;
  c.simd_lanes = 16;
  EXPECT_THROW(EventModel(8, 8, c, 1), std::invalid_argument);
  EXPECT_EQ(resolve_simd_lanes(0, "x"), widest_simd_lanes());
  EXPECT_EQ(resolve_simd_lanes(1, "x"), 1);
  if (widest_simd_lanes() < 8) {
    EXPECT_THROW(resolve_simd_lanes(8, "x"), std::invalid_argument);
  }
}

}  // namespace
}  // namespace evrace::sim
