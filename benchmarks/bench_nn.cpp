// Sparse CNN engine kernels at the paper network's sizes: submanifold 3x3 convolutions on a
// gate-like 10,000-site input in the 191 x 255 plane, and at 11 x 15 with 128 -> 256 channels;
// rulebook construction; the full recurrent detector per window (1 and 2 threads), the dense VGG
// baseline on the same window, and a 15-lane training step. Rates are counted as 2 * pairs * Cin * Cout FLOP per pass.
//
//   cmake --build build --target bench_nn && ./build/benchmarks/bench_nn

#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <string>
#include <memory>
#include <vector>

#include "evrace/nn/allocator_tuning.hpp"
#include "evrace/nn/batch_norm_relu.hpp"
#include "evrace/nn/sparse_max_pool3x3s2.hpp"
#include "evrace/nn/models.hpp"
#include "evrace/nn/random.hpp"
#include "evrace/nn/yolo.hpp"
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

// Batch norm + ReLU in training mode (batch statistics), forward and backward; args: sites,
// channels. The sizes of block 1 (about 5,500 sites x 16) and block 3 (1,700 x 64).
void BM_BatchNormReluTrain(benchmark::State& state) {
  const auto n = static_cast<int>(state.range(0));
  const auto channels = static_cast<int>(state.range(1));
  const ActiveSetPtr sites = gate_like_sites(191, 255, n, 1);
  Random rng(3);
  const Tensor x = random_features(sites, channels, rng);
  const Tensor grad = random_features(sites, channels, rng);
  tune_allocator_for_inference();  // as evrace train does
  BatchNormReLU bn(channels, "bn");
  RunOptions run;
  run.record = true;
  run.training = true;
  for (auto _ : state) {
    Tensor y = bn.forward(x, run);
    Tensor g = bn.backward(grad, run);
    benchmark::DoNotOptimize(y.values.data());
    benchmark::DoNotOptimize(g.values.data());
  }
  state.counters["values"] = static_cast<double>(x.values.size());
}
BENCHMARK(BM_BatchNormReluTrain)->Args({5500, 16})->Args({1700, 64})->Unit(benchmark::kMicrosecond);

// Sparse 3x3 stride-2 max pool, forward recorded for backward (argmax kept) and backward; args:
// sites, channels (block 1's pool: about 5,500 sites x 16).
void BM_SparseMaxPoolTrain(benchmark::State& state) {
  const ActiveSetPtr sites = gate_like_sites(191, 255, static_cast<int>(state.range(0)), 1);
  Random rng(4);
  const auto channels = static_cast<int>(state.range(1));
  const Tensor x = random_features(sites, channels, rng);
  sites->downsample();  // the rulebook is built once, outside the timing
  tune_allocator_for_inference();
  SparseMaxPool3x3s2 pool("pool");
  RunOptions run;
  run.record = true;
  run.training = true;
  const Tensor y0 = pool.forward(x, run);
  const Tensor grad = random_features(y0.sites, channels, rng);
  pool.backward(grad, run);
  for (auto _ : state) {
    Tensor y = pool.forward(x, run);
    Tensor g = pool.backward(grad, run);
    benchmark::DoNotOptimize(y.values.data());
    benchmark::DoNotOptimize(g.values.data());
  }
}
BENCHMARK(BM_SparseMaxPoolTrain)->Args({5500, 16})->Args({1700, 64})->Unit(benchmark::kMicrosecond);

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

// A gate-like window as the model sees it: the rulebooks are rebuilt every window (the input's
// active set is new), so the input set is re-created inside the timing. [off, on] counts 1-3.
Tensor window_input(const ActiveSetPtr& proto, int lanes, Random& rng) {
  std::vector<Site> sites;
  for (int b = 0; b < lanes; ++b)
    for (const Site& s : proto->sites()) sites.push_back({b, s.row, s.col});
  Matrix v(static_cast<Eigen::Index>(sites.size()), 2);
  for (Eigen::Index i = 0; i < v.size(); ++i) v.data()[i] = static_cast<float>(1 + static_cast<int>(rng.uniform() * 3));
  return make_sparse(ActiveSet::create(191, 255, lanes, std::move(sites)), std::move(v));
}

// Full recurrent detector (paper sizes), inference: one window per iteration, the GRU state
// carried across iterations. Args: active sites, threads.
void BM_RecurrentDetectorWindow(benchmark::State& state) {
  const ActiveSetPtr proto = gate_like_sites(191, 255, static_cast<int>(state.range(0)), 1);
  const int threads = static_cast<int>(state.range(1));
  RecurrentDetector model;
  model.initialize(1);
  std::unique_ptr<ThreadPool> pool = threads > 1 ? std::make_unique<ThreadPool>(threads) : nullptr;
  RunOptions run;
  run.pool = pool.get();
  Random rng(3);
  const Tensor x = window_input(proto, 1, rng);
  RecurrentState hidden;
  for (auto _ : state) {
    const Tensor input = make_sparse(ActiveSet::create(191, 255, 1, x.sites->sites()), x.values);
    Tensor y = model.forward(input, hidden, run);
    const auto boxes = decode(y.values.data(), y.values.cols(), YoloGeometry{});
    benchmark::DoNotOptimize(boxes.data());
  }
  state.counters["sites"] = proto->size();
}
BENCHMARK(BM_RecurrentDetectorWindow)
    ->ArgNames({"sites", "threads"})
    ->Args({10000, 1})
    ->Args({10000, 2})
    ->Args({5000, 1})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// Where a window's time goes: each backbone layer, the GRU and the head timed separately
// (milliseconds per window as counters named after the layers), with the active sites after
// each stride-2 stage. One thread.
void BM_RecurrentDetectorLayers(benchmark::State& state) {
  const ActiveSetPtr proto = gate_like_sites(191, 255, 10000, 1);
  RecurrentDetector model;
  model.initialize(1);
  RunOptions run;
  Random rng(3);
  const Tensor x = window_input(proto, 1, rng);
  std::vector<std::pair<std::string, double>> seconds;
  const auto timed = [&](size_t slot, const std::string& name, const auto& f) {
    const auto t0 = std::chrono::steady_clock::now();
    auto out = f();
    const double dt = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (seconds.size() <= slot) seconds.emplace_back(name, 0.0);
    seconds[slot].second += dt;
    return out;
  };
  RecurrentState hidden;
  for (auto _ : state) {
    size_t slot = 0;
    Tensor t = timed(slot++, "input_set", [&] { return make_sparse(ActiveSet::create(191, 255, 1, x.sites->sites()), x.values); });
    for (const auto& layer : model.backbone().layers()) {
      t = timed(slot++, layer->name(), [&] { return layer->forward(t, run); });
      if (layer->name().ends_with("pool") || layer->name() == "reduce.conv") state.counters["sites_" + layer->name()] = t.sites->size();
    }
    Tensor h = hidden.empty() ? model.gru().zero_state(t) : hidden.h;
    h = timed(slot++, "gru", [&] { return model.gru().step(t, h, run); });
    hidden.h = h;
    Tensor y = timed(slot++, "head", [&] { return model.head().forward(h, run); });
    benchmark::DoNotOptimize(y.values.data());
  }
  for (const auto& [name, total] : seconds) state.counters["ms_" + name] = 1e3 * total / static_cast<double>(state.iterations());
}
BENCHMARK(BM_RecurrentDetectorLayers)->Unit(benchmark::kMillisecond);

// The dense VGG baseline (SPEC.md section 3) on the same window, densified. Args: threads
// (the dense conv parallelises over samples only, so 1 window uses one thread).
void BM_DenseVggWindow(benchmark::State& state) {
  const ActiveSetPtr proto = gate_like_sites(191, 255, 10000, 1);
  DenseVgg model;
  model.initialize(1);
  RunOptions run;
  Random rng(3);
  const Tensor x = window_input(proto, 1, rng);
  Matrix dense = Matrix::Zero(1, 2 * 191 * 255);
  for (int32_t i = 0; i < x.sites->size(); ++i) {
    const Site& s = x.sites->sites()[i];
    for (int c = 0; c < 2; ++c) dense(0, c * 191 * 255 + s.row * 255 + s.col) = x.values(i, c);
  }
  const Tensor input = make_dense(dense, 2, 191, 255);
  for (auto _ : state) {
    Tensor y = model.forward(input, run);
    benchmark::DoNotOptimize(y.values.data());
  }
}
BENCHMARK(BM_DenseVggWindow)->UseRealTime()->Unit(benchmark::kMillisecond);

// Training: 15 lanes, forward + YOLO loss + backward of one recurrent step, no optimiser step.
// Args: threads. Reports windows (lanes) per second.
void BM_RecurrentDetectorTrainStep(benchmark::State& state) {
  const int lanes = 15;
  const ActiveSetPtr proto = gate_like_sites(191, 255, 10000, 1);
  const int threads = static_cast<int>(state.range(0));
  RecurrentDetector model;
  model.initialize(1);
  std::unique_ptr<ThreadPool> pool = threads > 1 ? std::make_unique<ThreadPool>(threads) : nullptr;
  RunOptions run;
  run.pool = pool.get();
  run.training = run.record = true;
  Random rng(3);
  const Tensor x = window_input(proto, lanes, rng);
  const std::vector<std::vector<Box>> truth(lanes, std::vector<Box>{{40, 60, 90, 90}});
  for (auto _ : state) {
    RecurrentState hidden;
    const Tensor y = model.forward(x, hidden, run);
    const YoloLoss l = yolo_loss(y.values.cast<double>(), truth, YoloGeometry{});
    model.backward({make_dense(l.gradient.cast<float>(), 385, 1, 1)}, run);
  }
  state.counters["windows_per_s"] = benchmark::Counter(lanes, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK(BM_RecurrentDetectorTrainStep)->Arg(1)->Arg(2)->UseRealTime()->Unit(benchmark::kMillisecond)->Iterations(2);

// The window again after tune_allocator_for_inference() (what a node main would call). Registered
// last because the setting is process-wide and stays for the rest of the run.
void BM_RecurrentDetectorWindowTunedMalloc(benchmark::State& state) {
  if (!tune_allocator_for_inference()) state.SkipWithError("allocator tuning not supported");
  BM_RecurrentDetectorWindow(state);
}
BENCHMARK(BM_RecurrentDetectorWindowTunedMalloc)
    ->ArgNames({"sites", "threads"})
    ->Args({10000, 1})
    ->Args({10000, 2})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
