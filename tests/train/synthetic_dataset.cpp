#include "synthetic_dataset.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <fmt/core.h>
#include <unistd.h>  // getpid

#include "evrace/events/boxes.hpp"
#include "evrace/events/files.hpp"
#include "evrace/nn/random.hpp"

namespace evrace::train::testing {

namespace fs = std::filesystem;
namespace ev = evrace::events;

void write_synthetic_recording(const fs::path& folder, const std::string& stem, const SyntheticOptions& o) {
  fs::create_directories(folder);
  nn::Random rng(o.seed);
  constexpr double kW = 240.0, kH = 180.0;
  double size = 40.0 + 50.0 * rng.uniform();
  double x = rng.uniform() * (kW - size), y = rng.uniform() * (kH - size);
  double vx = (rng.uniform() < 0.5 ? -1.0 : 1.0) * (0.4 + 0.6 * rng.uniform());  // px per ms
  double vy = (rng.uniform() < 0.5 ? -1.0 : 1.0) * (0.2 + 0.5 * rng.uniform());
  std::vector<ev::Event> events;
  std::vector<ev::Box> boxes;
  const double tick_ms = static_cast<double>(o.tick_us) / 1000.0;
  for (int64_t t0 = 0; t0 < o.duration_us; t0 += o.tick_us) {
    if (o.with_gate) {
      ev::Box b;
      b.t_us = static_cast<uint64_t>(t0 + o.tick_us / 2);
      b.x = static_cast<float>(x);
      b.y = static_cast<float>(y);
      b.w = static_cast<float>(size);
      b.h = static_cast<float>(size);
      b.track_id = 1;
      boxes.push_back(b);
    }
    std::vector<ev::Event> tick;
    const double thickness = size / 5.0;
    for (int32_t i = 0; i < o.events_per_tick; ++i) {
      ev::Event e;
      const double u = rng.uniform();
      double ex = 0, ey = 0;
      if (!o.with_gate || u < o.noise_fraction) {
        ex = rng.uniform() * kW;
        ey = rng.uniform() * kH;
        e.p = rng.uniform() < 0.5 ? 1 : 0;
      } else {
        // A point on the outer or the inner square's perimeter, jittered by a pixel.
        const bool outer = rng.uniform() < 0.5;
        const double s = outer ? size : size - 2.0 * thickness;
        const double ox = outer ? x : x + thickness, oy = outer ? y : y + thickness;
        const double along = rng.uniform() * 4.0 * s;
        const int side = static_cast<int>(along / s);
        const double a = along - side * s;
        if (side == 0) { ex = ox + a; ey = oy; }
        else if (side == 1) { ex = ox + s; ey = oy + a; }
        else if (side == 2) { ex = ox + s - a; ey = oy + s; }
        else { ex = ox; ey = oy + s - a; }
        ex += rng.uniform() * 2.0 - 1.0;
        ey += rng.uniform() * 2.0 - 1.0;
        // Leading edges brighten (ON), trailing edges darken (OFF), by the horizontal motion.
        const bool right_edge = (side == 1) == outer;
        e.p = (vx > 0) == right_edge ? 1 : 0;
      }
      e.x = static_cast<uint16_t>(std::clamp(ex, 0.0, kW - 1.0));
      e.y = static_cast<uint16_t>(std::clamp(ey, 0.0, kH - 1.0));
      e.t_ns = (t0 + static_cast<int64_t>(rng.uniform() * static_cast<double>(o.tick_us))) * 1000;
      tick.push_back(e);
    }
    std::stable_sort(tick.begin(), tick.end(), [](const ev::Event& a, const ev::Event& b) { return a.t_ns < b.t_ns; });
    events.insert(events.end(), tick.begin(), tick.end());
    // Move, bouncing off the borders.
    x += vx * tick_ms;
    y += vy * tick_ms;
    if (x < 0 || x + size > kW) { vx = -vx; x = std::clamp(x, 0.0, kW - size); }
    if (y < 0 || y + size > kH) { vy = -vy; y = std::clamp(y, 0.0, kH - size); }
  }
  auto writer = ev::open_writer(folder / (stem + "_td.dat"), {240, 180});
  writer->write(events);
  writer->close();
  ev::write_boxes(folder / (stem + "_bbox.npy"), boxes);
}

void write_synthetic_dataset(const fs::path& root, int n_train, int n_val, int n_test, SyntheticOptions options) {
  const struct {
    const char* split;
    int n;
  } splits[] = {{"train", n_train}, {"val", n_val}, {"test", n_test}};
  uint64_t seed = options.seed * 1000;
  for (const auto& s : splits) {
    for (int i = 0; i < s.n; ++i) {
      options.seed = ++seed;
      const char* light = i % 3 == 0 ? "100light" : (i % 3 == 1 ? "50light" : "10light_gatemoved");
      write_synthetic_recording(root / s.split, fmt::format("01-01-2024_00-00-{:02d}_{}_{}", i, 1704067200 + i, light),
                                options);
    }
  }
}

fs::path fresh_temp_dir(const std::string& name) {
  // Per process: ctest runs the tests of one fixture in parallel processes, each building the
  // fixture's folder in SetUpTestSuite.
  const fs::path p = fs::temp_directory_path() /
                     ("evrace_test_train_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

}  // namespace evrace::train::testing
