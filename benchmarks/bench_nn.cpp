// Sparse CNN engine kernels at the paper network's sizes: submanifold 3x3 convolutions on a
// gate-like 10,000-site input in the 191 x 255 plane, and at 11 x 15 with 128 -> 256 channels;
// rulebook construction. Rates are counted as 2 * pairs * Cin * Cout FLOP per pass.
//
//   cmake --build build --target bench_nn && ./build/benchmarks/bench_nn

#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>
#include <vector>

#include "evrace/nn/random.hpp"
#include "evrace/nn/submanifold_conv3x3.hpp"
#include "evrace/nn/thread_pool.hpp"

namespace {

using namespace evrace::nn;

// Gate-like sites: the outlines (3 px thick) of a few squares of different sizes, plus uniform
// noise, until `target` distinct sites are active.
ActiveSetPtr gate_like_sites(int rows, int cols, int target, uint64_t seed) {
  Random rng(seed);
  std::vector<uint8_t> on(static_cast<size_t>(rows) * cols, 0);
  int count = 0;
  const auto set = [&](int r, int c) {
    if (r < 0 || r >= rows || c < 0 || c >= cols || count >= target) return;
    uint8_t& cell = on[static_cast<size_t>(r) * cols + c];
    if (cell == 0) {
      cell = 1;
      ++count;
    }
  };
  const int squares[][3] = {{40, 60, 90}, {20, 170, 50}, {110, 30, 60}, {100, 150, 80}};
  for (const auto& sq : squares) {
    for (int t = 0; t < 3; ++t)
      for (int i = 0; i < sq[2]; ++i) {
        set(sq[0] + t, sq[1] + i);
        set(sq[0] + sq[2] - 1 - t, sq[1] + i);
        set(sq[0] + i, sq[1] + t);
        set(sq[0] + i, sq[1] + sq[2] - 1 - t);
      }
  }
  while (count < target) {
    set(static_cast<int>(rng.uniform() * rows), static_cast<int>(rng.uniform() * cols));
  }
  std::vector<Site> sites;
  for (int r = 0; r < rows; ++r)
    for (int c = 0; c < cols; ++c)
      if (on[static_cast<size_t>(r) * cols + c]) sites.push_back({0, r, c});
  return ActiveSet::create(rows, cols, 1, std::move(sites));
}

Tensor random_features(const ActiveSetPtr& sites, int channels, Random& rng) {
  Matrix v(sites->size(), channels);
  for (Eigen::Index i = 0; i < v.size(); ++i) v.data()[i] = static_cast<float>(rng.normal());
  return make_sparse(sites, std::move(v));
}

// Args: rows, cols, active sites, Cin, Cout, threads, backward (0/1).
void BM_SubmanifoldConv(benchmark::State& state) {
  const int rows = static_cast<int>(state.range(0));
  const int cols = static_cast<int>(state.range(1));
  const int cin = static_cast<int>(state.range(3));
  const int cout = static_cast<int>(state.range(4));
  const int threads = static_cast<int>(state.range(5));
  const bool backward = state.range(6) != 0;
  const ActiveSetPtr sites = gate_like_sites(rows, cols, static_cast<int>(state.range(2)), 1);
  Random rng(2);
  const Tensor x = random_features(sites, cin, rng);
  SubmanifoldConv3x3 conv(cin, cout, true);
  conv.initialize(rng);
  std::unique_ptr<ThreadPool> pool = threads > 1 ? std::make_unique<ThreadPool>(threads) : nullptr;
  RunOptions run;
  run.pool = pool.get();
  run.record = backward;
  const size_t pairs = sites->submanifold_rules().pair_count();  // built once, outside the timing
  Tensor grad = random_features(sites, cout, rng);
  for (auto _ : state) {
    Tensor y = conv.forward(x, run);
    if (backward) {
      Tensor g = conv.backward(grad, run);
      benchmark::DoNotOptimize(g.values.data());
    }
    benchmark::DoNotOptimize(y.values.data());
  }
  // Backward is two GEMMs per offset (input and weight gradient) on top of the forward one.
  const double passes = backward ? 3.0 : 1.0;
  state.counters["FLOP"] = benchmark::Counter(passes * 2.0 * static_cast<double>(pairs) * cin * cout,
                                              benchmark::Counter::kIsIterationInvariantRate);
  state.counters["sites"] = sites->size();
  state.counters["pairs_per_site"] = static_cast<double>(pairs) / sites->size();
}

BENCHMARK(BM_SubmanifoldConv)
    ->ArgNames({"rows", "cols", "sites", "cin", "cout", "threads", "bwd"})
    ->Args({191, 255, 10000, 2, 16, 1, 0})
    ->Args({191, 255, 10000, 2, 16, 2, 0})
    ->Args({191, 255, 10000, 16, 16, 1, 0})
    ->Args({191, 255, 10000, 16, 16, 2, 0})
    ->Args({191, 255, 10000, 16, 16, 1, 1})
    ->Args({11, 15, 165, 128, 256, 1, 0})
    ->Args({11, 15, 165, 128, 256, 2, 0})
    ->Args({11, 15, 165, 256, 256, 1, 1})
    ->UseRealTime()
    ->Unit(benchmark::kMicrosecond);

void BM_RulebookSubmanifold(benchmark::State& state) {
  const ActiveSetPtr proto = gate_like_sites(191, 255, 10000, 1);
  for (auto _ : state) {
    const ActiveSetPtr sites = ActiveSet::create(191, 255, 1, proto->sites());
    benchmark::DoNotOptimize(sites->submanifold_rules().pair_count());
  }
  state.counters["sites"] = proto->size();
}
BENCHMARK(BM_RulebookSubmanifold)->Unit(benchmark::kMicrosecond);

void BM_RulebookDownsample(benchmark::State& state) {
  const ActiveSetPtr proto = gate_like_sites(191, 255, 10000, 1);
  for (auto _ : state) {
    const ActiveSetPtr sites = ActiveSet::create(191, 255, 1, proto->sites());
    benchmark::DoNotOptimize(sites->downsample().output->size());
  }
}
BENCHMARK(BM_RulebookDownsample)->Unit(benchmark::kMicrosecond);

}  // namespace
