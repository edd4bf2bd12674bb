// Simulator speed at 240 x 180: simulated seconds per CPU second (counter "x_real_time"), for the
// default configuration (random path, 4 gates, full noise model) and the spin test, plus the
// renderer and the event model alone.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <cstdlib>
#include <vector>

#include "evrace/sim/simd.hpp"
#include "evrace/sim/simulator.hpp"

namespace {

using evrace::sim::SimConfig;
using evrace::sim::Simulator;
using evrace::sim::TrajectoryKind;

void run_sim(benchmark::State& state, SimConfig config) {
  Simulator sim(config);
  std::vector<evrace::events::Event> ev;
  std::vector<evrace::events::Box> boxes;
  const int64_t chunk_ns = 100'000'000;  // 0.1 s simulated per iteration
  int64_t t = 0;
  uint64_t events = 0;
  uint64_t box_count = 0;
  for (auto _ : state) {
    ev.clear();
    boxes.clear();
    t += chunk_ns;
    sim.run_until(t, ev, boxes);
    events += ev.size();
    box_count += boxes.size();
  }
  const double sim_s = static_cast<double>(t) * 1e-9;
  state.counters["x_real_time"] = benchmark::Counter(sim_s, benchmark::Counter::kIsRate);
  state.counters["ev_per_sim_s"] = static_cast<double>(events) / sim_s;
  state.counters["boxes_per_sim_s"] = static_cast<double>(box_count) / sim_s;
  state.counters["samples_per_sim_s"] = static_cast<double>(sim.stats().samples) / sim_s;
  state.counters["render_share"] =
      sim.stats().render_s / (sim.stats().render_s + sim.stats().events_s);
}

void BM_SimDefaultRandomPath(benchmark::State& state) { run_sim(state, SimConfig{}); }
BENCHMARK(BM_SimDefaultRandomPath)->Unit(benchmark::kMillisecond)->Iterations(30);

// The default path at a fixed pixel-loop width: arg = simd_lanes (1 scalar, 4 SSE2, 8 AVX2; the
// same events at every width), to compare the widths side by side.
void BM_SimLanes(benchmark::State& state) {
  const auto lanes = static_cast<int>(state.range(0));
  if (lanes > evrace::sim::widest_simd_lanes()) {
    state.SkipWithError("this CPU does not run that many lanes");
    return;
  }
  SimConfig c;
  c.render.simd_lanes = lanes;
  c.events.simd_lanes = lanes;
  run_sim(state, c);
}
BENCHMARK(BM_SimLanes)->Arg(1)->Arg(4)->Arg(8)->Unit(benchmark::kMillisecond)->Iterations(30);

// Sampling bound on the same seed and path: arg = flow_px_per_sample x 10 (0 = the older
// log-change bound), to compare speed, event rate and boxes.
void BM_SimSamplingBound(benchmark::State& state) {
  SimConfig c;
  c.sampling.flow_px_per_sample = static_cast<double>(state.range(0)) / 10.0;
  run_sim(state, c);
}
BENCHMARK(BM_SimSamplingBound)->Arg(0)->Arg(5)->Arg(10)->Arg(15)->Arg(20)->Arg(30)->Unit(benchmark::kMillisecond)->Iterations(30);

// Fidelity of the sampling bound: the default path's first 0.3 s at a flow bound of arg0 / 10 px
// against a 0.25 px reference, events counted per pixel, polarity and 5 ms bin. Counters:
// "misplaced" = sum |count - reference| / reference events (0 = the same events in the same
// bins), "events_vs_ref" = events / reference events. arg1 = 0 turns the photoreceptor low-pass
// off (in the run and its reference): what the filter's step adds to the error.
std::vector<evrace::events::Event> first_300ms(double flow_px, bool filter) {
  SimConfig c;
  c.sampling.flow_px_per_sample = flow_px;
  if (!filter) c.events.cutoff_hz = 0;
  Simulator sim(c);
  std::vector<evrace::events::Event> ev;
  std::vector<evrace::events::Box> boxes;
  sim.run_until(300'000'000, ev, boxes);
  return ev;
}

std::vector<int32_t> binned(const std::vector<evrace::events::Event>& ev) {
  constexpr int64_t bin_ns = 5'000'000;
  std::vector<int32_t> counts(240 * 180 * 2 * 60, 0);
  for (const auto& e : ev) {
    const auto b = static_cast<size_t>(std::min<int64_t>(e.t_ns / bin_ns, 59));
    ++counts[((b * 180 + e.y) * 240 + e.x) * 2 + e.p];
  }
  return counts;
}

void BM_SimSamplingFidelity(benchmark::State& state) {
  const bool filter = state.range(1) != 0;
  static const std::vector<evrace::events::Event> references[2] = {first_300ms(0.25, false),
                                                                   first_300ms(0.25, true)};
  const std::vector<evrace::events::Event>& reference = references[filter ? 1 : 0];
  const std::vector<int32_t> ref_bins = binned(reference);
  std::vector<evrace::events::Event> ev;
  for (auto _ : state) ev = first_300ms(static_cast<double>(state.range(0)) / 10.0, filter);
  const std::vector<int32_t> bins = binned(ev);
  double diff = 0;
  for (size_t i = 0; i < bins.size(); ++i) diff += std::abs(bins[i] - ref_bins[i]);
  state.counters["misplaced"] = diff / static_cast<double>(reference.size());
  state.counters["events_vs_ref"] =
      static_cast<double>(ev.size()) / static_cast<double>(reference.size());
}
BENCHMARK(BM_SimSamplingFidelity)
    ->ArgsProduct({{5, 10, 15, 20, 30}, {1, 0}})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);

void BM_SimSpin(benchmark::State& state) {
  SimConfig c;
  c.trajectory.kind = TrajectoryKind::Spin;
  c.trajectory.spin_rate_radps = static_cast<double>(state.range(0)) * 0.5;
  run_sim(state, c);
}
BENCHMARK(BM_SimSpin)->Arg(1)->Arg(6)->Unit(benchmark::kMillisecond)->Iterations(10);

void BM_RenderFrame(benchmark::State& state) {
  SimConfig c;
  c.render.aa_grid = static_cast<int>(state.range(0));
  const auto scene = evrace::sim::build_scene(c.scene, 1);
  evrace::sim::Renderer r(evrace::sim::build_camera(c.camera), c.render);
  evrace::sim::Frame f;
  const auto pose = evrace::sim::pose_from_ypr({2, 3, 1.5}, 0.3, 0, 0);
  double t = 0;
  for (auto _ : state) {
    r.render(scene, pose, t, f);
    t += 1e-3;
    benchmark::DoNotOptimize(f.intensity.data());
  }
}
BENCHMARK(BM_RenderFrame)->Arg(1)->Arg(3)->Unit(benchmark::kMicrosecond);  // aa_grid

void BM_EventModelStep(benchmark::State& state) {
  const SimConfig c;
  evrace::sim::EventModel m(240, 180, c.events, 1);
  std::vector<float> a(240 * 180), b(240 * 180);
  for (size_t i = 0; i < a.size(); ++i) {
    a[i] = 40.0f + static_cast<float>(i % 240);
    b[i] = a[i] * 1.05f;
  }
  m.reset(a.data(), 0);
  std::vector<evrace::events::Event> out;
  int64_t t = 0;
  bool flip = false;
  for (auto _ : state) {
    out.clear();
    t += 1'000'000;
    m.step(flip ? a.data() : b.data(), t, out);
    flip = !flip;
  }
}
BENCHMARK(BM_EventModelStep)->Unit(benchmark::kMicrosecond);

}  // namespace
