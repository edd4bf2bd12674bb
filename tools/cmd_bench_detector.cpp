// evrace bench detector: the recurrent detector's per-window latency on realistic windows.
//
// Windows come from evrace's own simulator (default SimConfig, random trajectory, --seed): its
// event stream is cut into non-overlapping 10,000-event windows, placed into the 191 x 255 plane
// (PlaneMapping Pad) and turned into sparse inputs, as the detector node does. For each thread
// count the windows run in order with the GRU state carried; a window's time covers
// make_input_from (active set), the forward (rulebooks included) and YOLO decoding. Beside it, the
// SAME network and weights through the dense path (full-plane convs masked to the active sets,
// nn/masked_dense_path.hpp). Then training throughput: forward + YOLO loss + backward over a few
// recurrent steps of --train-lanes lanes. Peak memory (VmHWM) is reset before each phase
// (/proc/self/clear_refs), so the training peak does not mask the inference one.
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "evrace/detector/detector_model.hpp"
#include "evrace/detector/window_inference.hpp"
#include "evrace/events/histogram.hpp"
#include "evrace/events/window.hpp"
#include "evrace/nn/kernels.hpp"
#include "evrace/nn/masked_dense_path.hpp"
#include "evrace/nn/model_file.hpp"
#include "evrace/nn/models.hpp"
#include "evrace/nn/yolo.hpp"
#include "evrace/sim/simulator.hpp"
#include "progress.hpp"

namespace evrace::tools {

namespace {

using Clock = std::chrono::steady_clock;

struct BenchDetectorOptions {
  int windows = 20;
  std::vector<int> threads{1, 2};
  int warmup = 3;
  std::string model_path;
  uint64_t init_seed = 1;
  uint64_t sim_seed = 1;
  int window_events = static_cast<int>(events::kDefaultWindowEvents);
  int train_lanes = 15;
  int train_steps = 2;
  bool no_dense = false;
  bool no_train = false;
  bool portable_kernels = false;
  bool float_weights = false;  // keep the head's float weights (no half copies)
  std::string kernels = "widest";  // widest, avx512, avx2, portable
  std::string json_path;
};

// CPU time of the whole process (all threads): on a shared machine the 1-thread figure is what
// the window costs one core, whatever the other processes take.
double process_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) / 1e6;
}

double ms_since(Clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}

double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto lo = static_cast<size_t>(pos);
  const size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

// "VmHWM:   123456 kB" -> MiB; -1 when /proc is not readable.
double proc_status_mib(const char* key) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(key, 0) == 0) return std::stod(line.substr(std::string(key).size())) / 1024.0;
  }
  return -1.0;
}

// Resets VmHWM to the current RSS (Linux clear_refs "5"); false when not permitted.
bool reset_peak_memory() {
  std::ofstream out("/proc/self/clear_refs");
  out << "5";
  out.flush();
  return static_cast<bool>(out);
}

// The simulator's events cut into sparse windows (plane coordinates, one lane each).
struct BenchWindows {
  events::Resolution sensor;
  std::vector<std::vector<events::Event>> events;  // what the detector receives
  std::vector<events::SparseInput> inputs;         // the same windows placed in the plane (dense path, training)
};

BenchWindows simulated_windows(const BenchDetectorOptions& o) {
  sim::SimConfig config;
  config.seed = o.sim_seed;
  sim::validate(config);
  sim::Simulator simulator(config);
  const size_t needed = static_cast<size_t>(o.windows) * static_cast<size_t>(o.window_events);
  std::vector<events::Event> stream;
  std::vector<events::Box> boxes;
  ProgressBar bar("simulating", needed, ProgressBar::Unit::Items, ProgressBar::Mode::Auto, stderr, "events");
  constexpr int64_t kStepNs = 20'000'000;
  constexpr int64_t kLimitNs = 120'000'000'000;  // 120 s of sensor time
  while (stream.size() < needed) {
    if (simulator.time_ns() >= kLimitNs) {
      throw std::runtime_error(fmt::format("bench detector: the simulator produced only {} events in {} s (seed {}), "
                                           "{} needed", stream.size(), kLimitNs / 1'000'000'000, o.sim_seed, needed));
    }
    simulator.run_until(simulator.time_ns() + kStepNs, stream, boxes);
    bar.update(std::min(stream.size(), needed));
  }
  bar.finish();
  const events::PlaneMapping mapping(simulator.resolution(), events::PlaneMapping::Mode::Pad);
  BenchWindows windows;
  windows.sensor = simulator.resolution();
  for (int w = 0; w < o.windows; ++w) {
    const std::span<const events::Event> slice(stream.data() + static_cast<size_t>(w) * o.window_events,
                                               static_cast<size_t>(o.window_events));
    windows.events.emplace_back(slice.begin(), slice.end());
    windows.inputs.push_back(events::make_sparse_input(slice, mapping));
  }
  return windows;
}

nn::Tensor to_tensor(const events::SparseInput& in) {
  return nn::make_input_from<events::SparseSite>(static_cast<int32_t>(in.rows), static_cast<int32_t>(in.cols),
                                                 in.batch_size, in.sites, in.features);
}

// Active sites per stage and the real multiply-adds of one sparse forward (after it ran, so the
// rulebooks are cached): rulebook pairs x Cin x Cout per conv, plus the head's two FC layers.
struct WindowWork {
  std::vector<int64_t> sites;  // input, blocks 2-5 (after each pool), reduce, GRU union
  double multiply_adds = 0;
};

const std::vector<std::string> kStageNames{"input (block 1)", "block 2", "block 3", "block 4", "block 5",
                                           "reduce (5x7)", "GRU union"};

WindowWork window_work(const nn::ModelConfig& c, const nn::Tensor& input, const nn::RecurrentState& state) {
  WindowWork w;
  nn::ActiveSetPtr set = input.sites;
  int32_t cin = c.input_channels;
  for (int b = 0; b < 5; ++b) {
    const auto ch = static_cast<double>(c.channels[static_cast<size_t>(b)]);
    w.sites.push_back(set->size());
    const auto pairs = static_cast<double>(set->submanifold_rules().pair_count());
    w.multiply_adds += pairs * (cin * ch + ch * ch);
    cin = c.channels[static_cast<size_t>(b)];
    if (b < 4) set = set->downsample().output;
  }
  const nn::Downsample& reduce = set->downsample();
  w.multiply_adds += static_cast<double>(reduce.rules.pair_count()) * cin * c.reduce_channels;
  w.sites.push_back(reduce.output->size());
  const nn::ActiveSet& gru = *state.h.sites;
  w.sites.push_back(gru.size());
  const double gru_in = 2.0 * c.reduce_channels;
  w.multiply_adds += 3.0 * static_cast<double>(gru.submanifold_rules().pair_count()) * gru_in * c.reduce_channels;
  const double flat = static_cast<double>(c.reduce_channels) * c.grid_rows() * c.grid_cols();
  w.multiply_adds += input.sites->batch_size() * (flat * c.hidden_features + double(c.hidden_features) * c.outputs());
  return w;
}

struct PathResult {
  std::string path;  // "sparse" or "dense"
  int threads = 1;
  std::vector<double> ms;      // wall time per window
  std::vector<double> cpu_ms;  // process CPU time per window (all threads)
  double multiply_adds = 0;  // summed over the windows
  double peak_mib = -1;
  size_t detections = 0;  // decoded boxes over all windows (random weights: meaningless, but used)
};

// Achieved rate over the wall time (what the latency shows) and over the CPU time.
double gflops(const PathResult& r, const std::vector<double>& times) {
  double total_ms = 0;
  for (double t : times) total_ms += t;
  return 2.0 * r.multiply_adds / (total_ms * 1e6);
}

// `profile` (may be null) collects the per-layer wall times of the timed windows.
// The deployed path (detector::WindowInference, as `evrace detect` and the node run it): a
// window's time covers the histogram and the plane mapping, the active set, the forward
// (rulebooks included), YOLO decoding, NMS and the boxes in sensor pixels.
PathResult run_sparse(nn::RecurrentDetector& model, const BenchWindows& windows, int threads, int warmup,
                      std::vector<WindowWork>* work, nn::LayerProfile* profile) {
  detector::DetectorModel detector_model(model, threads, "bench");
  detector::WindowInference inference(detector_model, events::PlaneMapping::Mode::Pad, nn::DecodeOptions{});
  detector::WindowJob job;
  job.sensor = windows.sensor;
  for (int w = 0; w < warmup; ++w) {
    job.events = windows.events[static_cast<size_t>(w) % windows.events.size()];
    inference.run(job);
  }
  PathResult r;
  r.path = "sparse";
  r.threads = threads;
  detector_model.set_profile(profile);
  ProgressBar bar(fmt::format("sparse, {} thread(s)", threads), windows.events.size(), ProgressBar::Unit::Items,
                  ProgressBar::Mode::Auto, stderr, "windows");
  for (size_t w = 0; w < windows.events.size(); ++w) {
    job.events = windows.events[w];
    job.index = w;
    job.reset_before = w == 0;  // the warm-up windows' state is dropped
    const double c0 = process_cpu_ms();
    const auto t0 = Clock::now();
    const detector::WindowResult result = inference.run(job);
    r.ms.push_back(ms_since(t0));
    r.cpu_ms.push_back(process_cpu_ms() - c0);
    const WindowWork ww = window_work(model.config(), to_tensor(windows.inputs[w]), detector_model.state());
    r.multiply_adds += ww.multiply_adds;
    if (work != nullptr) work->push_back(ww);
    bar.add(1);
    r.detections += result.detections.size();
  }
  return r;
}

PathResult run_dense(nn::RecurrentDetector& model, const std::vector<events::SparseInput>& windows, int threads,
                     int warmup) {
  std::unique_ptr<nn::ThreadPool> pool = threads > 1 ? std::make_unique<nn::ThreadPool>(threads) : nullptr;
  nn::RunOptions run;
  run.pool = pool.get();
  const nn::YoloGeometry geometry = model.config().yolo_geometry();
  nn::RecurrentState state;
  for (int w = 0; w < warmup; ++w) {
    nn::masked_dense_forward(model, to_tensor(windows[static_cast<size_t>(w) % windows.size()]), state, run);
  }
  state.reset();
  PathResult r;
  r.path = "dense";
  r.threads = threads;
  ProgressBar bar(fmt::format("dense, {} thread(s)", threads), windows.size(), ProgressBar::Unit::Items,
                  ProgressBar::Mode::Auto, stderr, "windows");
  for (const events::SparseInput& window : windows) {
    nn::DensePathStats stats;
    const double c0 = process_cpu_ms();
    const auto t0 = Clock::now();
    const nn::Tensor y = nn::masked_dense_forward(model, to_tensor(window), state, run, &stats);
    const auto boxes = nn::decode(y.values.data(), y.values.cols(), geometry);
    r.ms.push_back(ms_since(t0));
    r.cpu_ms.push_back(process_cpu_ms() - c0);
    r.multiply_adds += stats.multiply_adds;
    bar.add(1);
    r.detections += boxes.size();
  }
  return r;
}

struct TrainResult {
  int threads = 1;
  double seconds = 0;
  double cpu_seconds = 0;  // process CPU time (all threads)
  double windows_per_s = 0;
  double peak_mib = -1;
};

// Truncated BPTT over `steps` windows of `lanes` lanes (lane b at step t reads window
// (b * steps + t) mod N): forward with training + record, YOLO loss against one fixed box per
// lane (throughput only), backward through every step. No optimiser step.
TrainResult run_training(nn::RecurrentDetector& model, const std::vector<events::SparseInput>& windows, int threads,
                         int lanes, int steps) {
  std::unique_ptr<nn::ThreadPool> pool = threads > 1 ? std::make_unique<nn::ThreadPool>(threads) : nullptr;
  nn::RunOptions run;
  run.pool = pool.get();
  run.training = true;
  run.record = true;
  const nn::YoloGeometry geometry = model.config().yolo_geometry();
  std::vector<nn::Tensor> inputs;
  for (int t = 0; t < steps; ++t) {
    std::vector<nn::Site> sites;
    std::vector<float> features;
    for (int b = 0; b < lanes; ++b) {
      const events::SparseInput& w = windows[static_cast<size_t>(b * steps + t) % windows.size()];
      for (size_t i = 0; i < w.sites.size(); ++i) {
        sites.push_back({b, w.sites[i].row, w.sites[i].col});
        features.push_back(w.features[2 * i]);
        features.push_back(w.features[2 * i + 1]);
      }
    }
    inputs.push_back(nn::make_input(model.config().rows, model.config().cols, lanes, sites, features));
  }
  const std::vector<std::vector<nn::Box>> truth(static_cast<size_t>(lanes), std::vector<nn::Box>{{60, 80, 70, 70}});
  model.zero_grad();
  ProgressBar bar(fmt::format("training, {} thread(s)", threads), static_cast<uint64_t>(steps) * 2,
                  ProgressBar::Unit::Items, ProgressBar::Mode::Auto, stderr, "passes");
  const double c0 = process_cpu_ms();
  const auto t0 = Clock::now();
  nn::RecurrentState state;
  std::vector<nn::Tensor> grads;
  for (const nn::Tensor& x : inputs) {
    const nn::Tensor y = model.forward(x, state, run);
    const nn::YoloLoss loss = nn::yolo_loss(y.values.cast<double>(), truth, geometry);
    grads.push_back(nn::make_dense(loss.gradient.cast<float>(), model.config().outputs(), 1, 1));
    bar.add(1);
  }
  model.backward(grads, run);
  bar.add(static_cast<uint64_t>(steps));
  TrainResult r;
  r.threads = threads;
  r.seconds = ms_since(t0) / 1e3;
  r.cpu_seconds = (process_cpu_ms() - c0) / 1e3;
  r.windows_per_s = lanes * steps / r.seconds;
  return r;
}

// Where the sparse forward's time goes, per layer (mean ms per window and share of the window).
void print_profile(const nn::LayerProfile& profile, const PathResult& run) {
  const auto n = static_cast<double>(run.ms.size());
  double window_ms = 0;
  for (double t : run.ms) window_ms += t;
  window_ms /= n;
  fmt::print("\nwhere a window's time goes (sparse, {} thread(s), mean over the windows):\n", run.threads);
  for (const nn::LayerProfile::Entry& e : profile.entries()) {
    fmt::print("  {:<16} {:>7.2f} ms {:>5.1f} %\n", e.name, e.ms / n, 100.0 * e.ms / n / window_ms);
  }
  const double rest = window_ms - profile.total_ms() / n;
  fmt::print("  {:<16} {:>7.2f} ms {:>5.1f} %   (active set of the input, YOLO decoding)\n", "outside layers", rest,
             100.0 * rest / window_ms);
}

void run_bench_detector(const BenchDetectorOptions& o) {
  if (o.windows < 1 || o.warmup < 0 || o.window_events < 1 || o.train_lanes < 1 || o.train_steps < 1) {
    throw std::invalid_argument(fmt::format("bench detector: --windows {}, --warmup {}, --window-events {}, "
                                            "--train-lanes {}, --train-steps {}: counts must be positive "
                                            "(warmup may be 0)", o.windows, o.warmup, o.window_events,
                                            o.train_lanes, o.train_steps));
  }
  for (int t : o.threads) {
    if (t < 1 || t > 256) throw std::invalid_argument(fmt::format("bench detector: --threads {}: must be 1..256", t));
  }
  if (o.kernels == "avx512") nn::set_kernel_set(nn::KernelSet::kAvx512);
  if (o.kernels == "avx2") nn::set_kernel_set(nn::KernelSet::kAvx2);
  if (o.kernels == "portable" || o.portable_kernels) nn::set_vector_kernels(false);
  nn::ModelConfig config = nn::ModelConfig::paper();
  if (!o.model_path.empty()) {
    const nn::ModelFileHeader header = nn::read_model_header(o.model_path);
    if (header.architecture != "recurrent_detector") {
      throw std::runtime_error(fmt::format("bench detector: {} holds a '{}' model, a recurrent_detector is needed",
                                           o.model_path, header.architecture));
    }
    config = header.config;
  }
  nn::RecurrentDetector model(config);
  if (o.model_path.empty()) {
    model.initialize(o.init_seed);
  } else {
    nn::load_model(o.model_path, model);
  }
  // As the detector runs it (DetectorModel): an fp16 model's head from half weight copies.
  const int half_layers = o.float_weights ? 0 : nn::use_half_weights(model.head());
  if (config.rows != static_cast<int32_t>(events::kPlaneRows) || config.cols != static_cast<int32_t>(events::kPlaneCols)) {
    throw std::runtime_error(fmt::format("bench detector: model plane {} x {}, the event plane is {} x {}", config.rows,
                                         config.cols, events::kPlaneRows, events::kPlaneCols));
  }

  const auto sim_t0 = Clock::now();
  const BenchWindows bench_windows = simulated_windows(o);
  const std::vector<events::SparseInput>& windows = bench_windows.inputs;
  const double sim_s = ms_since(sim_t0) / 1e3;

  const bool can_reset = reset_peak_memory();
  const double rss_before = proc_status_mib("VmRSS:");
  std::vector<PathResult> results;
  std::vector<WindowWork> work;
  nn::LayerProfile profile;  // of the first thread count
  for (int t : o.threads) {
    reset_peak_memory();
    const bool first = work.empty();
    results.push_back(run_sparse(model, bench_windows, t, o.warmup, first ? &work : nullptr, first ? &profile : nullptr));
    results.back().peak_mib = proc_status_mib("VmHWM:");
  }
  if (!o.no_dense) {
    for (int t : o.threads) {
      reset_peak_memory();
      results.push_back(run_dense(model, windows, t, o.warmup));
      results.back().peak_mib = proc_status_mib("VmHWM:");
    }
  }
  std::vector<TrainResult> training;
  if (!o.no_train) {
    for (int t : o.threads) {
      reset_peak_memory();
      training.push_back(run_training(model, windows, t, o.train_lanes, o.train_steps));
      training.back().peak_mib = proc_status_mib("VmHWM:");
    }
  }

  // ---- report ----
  fmt::print("evrace bench detector: recurrent detector ({}), {} windows of {} simulated events (seed {}, {:.1f} s "
             "to simulate), warm-up {}\n",
             o.model_path.empty() ? fmt::format("random init, seed {}", o.init_seed) : o.model_path, o.windows,
             o.window_events, o.sim_seed, sim_s, o.warmup);
  fmt::print("kernels: {}\n", nn::vector_kernels_active()
                                   ? fmt::format("vector ({} row-pointer GEMM)",
                                                 nn::kernel_set_name(nn::active_kernel_set()))
                                   : std::string("portable (Eigen GEMM on gathered rows)"));
  fmt::print("head: {} of 2 fully connected layers from half weight copies{}\n", half_layers,
             half_layers > 0 ? ""
             : o.float_weights ? " (--float-weights)"
                               : " (the weights are not all halves: an fp16 model file has them)");
  fmt::print("\nactive sites per stage (mean over the windows; min - max):\n");
  for (size_t s = 0; s < kStageNames.size(); ++s) {
    double sum = 0;
    int64_t lo = INT64_MAX, hi = 0;
    for (const WindowWork& w : work) {
      sum += static_cast<double>(w.sites[s]);
      lo = std::min(lo, w.sites[s]);
      hi = std::max(hi, w.sites[s]);
    }
    fmt::print("  {:<16} {:>8.0f}   ({} - {})\n", kStageNames[s], sum / static_cast<double>(work.size()), lo, hi);
  }
  print_profile(profile, results.front());
  fmt::print("\n{:<7} {:>7} {:>10} {:>8} {:>12} {:>9} {:>12} {:>12} {:>9}\n", "path", "threads", "median ms",
             "p90 ms", "median CPU ms", "GMAC/win", "GFLOP/s wall", "GFLOP/s CPU", "peak MiB");
  for (const PathResult& r : results) {
    fmt::print("{:<7} {:>7} {:>10.2f} {:>8.2f} {:>12.2f} {:>9.3f} {:>12.1f} {:>12.1f} {:>9.0f}\n", r.path, r.threads,
               percentile(r.ms, 0.5), percentile(r.ms, 0.9), percentile(r.cpu_ms, 0.5),
               r.multiply_adds / static_cast<double>(r.ms.size()) / 1e9, gflops(r, r.ms), gflops(r, r.cpu_ms),
               r.peak_mib);
  }
  fmt::print("(CPU ms = process CPU time per window, all threads: at 1 thread it is the cost on one core even "
             "when other processes share the machine; at 2 threads it includes the workers' waits)\n");
  fmt::print("(RSS before inference {:.0f} MiB: model, windows, libraries; peak = VmHWM during the phase{})\n",
             rss_before, can_reset ? "" : ", NOT reset between phases: /proc/self/clear_refs refused");
  for (const TrainResult& t : training) {
    fmt::print("training: {} lanes x {} steps, {} thread(s): {:.2f} s wall ({:.2f} s CPU), {:.2f} windows/s "
               "({:.2f} per CPU second), peak {:.0f} MiB\n", o.train_lanes, o.train_steps, t.threads, t.seconds,
               t.cpu_seconds, t.windows_per_s, o.train_lanes * o.train_steps / t.cpu_seconds, t.peak_mib);
  }

  const auto find = [&](const std::string& path, int threads) -> const PathResult* {
    for (const PathResult& r : results)
      if (r.path == path && r.threads == threads) return &r;
    return nullptr;
  };
  fmt::print("\n");
  const PathResult* sparse1 = find("sparse", 1);
  if (sparse1 != nullptr) {
    const double m = percentile(sparse1->ms, 0.5);
    const double c = percentile(sparse1->cpu_ms, 0.5);
    fmt::print("target 15 ms per window on one core: {} (median CPU time {:.2f} ms, wall {:.2f} ms)\n",
               c <= 15.0 ? "MET" : "NOT MET", c, m);
  }
  for (int t : o.threads) {
    const PathResult* s = find("sparse", t);
    const PathResult* d = find("dense", t);
    if (s == nullptr || d == nullptr) continue;
    const double ratio = percentile(d->cpu_ms, 0.5) / percentile(s->cpu_ms, 0.5);
    const double work_ratio = d->multiply_adds / s->multiply_adds;
    fmt::print("target sparse >= 5x dense, {} thread(s): {} ({:.1f}x in CPU time, {:.1f}x in wall time; the dense "
               "path does {:.1f}x the multiply-adds)\n", t, ratio >= 5.0 ? "MET" : "NOT MET", ratio,
               percentile(d->ms, 0.5) / percentile(s->ms, 0.5), work_ratio);
  }
  double peak = 0;
  for (const PathResult& r : results)
    if (r.path == "sparse") peak = std::max(peak, r.peak_mib);
  if (peak > 0) {
    fmt::print("target inference peak memory < 300 MB: {} ({:.0f} MB{})\n", peak * 1.048576 < 300 ? "MET" : "NOT MET",
               peak * 1.048576, can_reset ? "" : ", includes the simulator's peak");
  }

  if (!o.json_path.empty()) {
    nlohmann::json j;
    j["windows"] = o.windows;
    j["window_events"] = o.window_events;
    j["sim_seed"] = o.sim_seed;
    j["model"] = o.model_path.empty() ? "random" : o.model_path;
    j["init_seed"] = o.init_seed;
    j["rss_before_inference_mib"] = rss_before;
    j["peak_reset"] = can_reset;
    j["vector_kernels"] = nn::vector_kernels_active();
    j["kernel_set"] = nn::kernel_set_name(nn::active_kernel_set());
    j["half_weight_layers"] = half_layers;
    for (size_t s = 0; s < kStageNames.size(); ++s) {
      nlohmann::json per;
      for (const WindowWork& w : work) per.push_back(w.sites[s]);
      j["active_sites"][kStageNames[s]] = per;
    }
    for (const nn::LayerProfile::Entry& e : profile.entries()) {
      j["layers"].push_back({{"layer", e.name}, {"ms_per_window", e.ms / static_cast<double>(e.calls)}});
    }
    for (const PathResult& r : results) {
      j["inference"].push_back({{"path", r.path}, {"threads", r.threads}, {"ms", r.ms},
                                {"median_ms", percentile(r.ms, 0.5)}, {"p90_ms", percentile(r.ms, 0.9)},
                                {"cpu_ms", r.cpu_ms}, {"median_cpu_ms", percentile(r.cpu_ms, 0.5)},
                                {"multiply_adds_per_window", r.multiply_adds / static_cast<double>(r.ms.size())},
                                {"gflops_wall", gflops(r, r.ms)}, {"gflops_cpu", gflops(r, r.cpu_ms)}, {"peak_mib", r.peak_mib}, {"detections", r.detections}});
    }
    for (const TrainResult& t : training) {
      j["training"].push_back({{"threads", t.threads}, {"lanes", o.train_lanes}, {"steps", o.train_steps},
                               {"seconds", t.seconds}, {"cpu_seconds", t.cpu_seconds}, {"windows_per_s", t.windows_per_s}, {"peak_mib", t.peak_mib}});
    }
    if (o.json_path == "-") {
      fmt::print("{}\n", j.dump(2));
    } else {
      std::ofstream out(o.json_path);
      out << j.dump(2) << "\n";
      if (!out) throw std::runtime_error("bench detector: cannot write " + o.json_path);
    }
  }
}

}  // namespace

void register_bench_detector(CLI::App& bench) {
  auto options = std::make_shared<BenchDetectorOptions>();
  CLI::App* cmd = bench.add_subcommand(
      "detector", "Recurrent detector per-window latency (sparse vs the same network dense), memory, training rate");
  cmd->add_option("--windows", options->windows, "Simulated windows to time (GRU state carried across them)")
      ->capture_default_str();
  cmd->add_option("--threads", options->threads, "Thread counts to measure, e.g. 1,2")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--warmup", options->warmup, "Untimed windows before each measurement")->capture_default_str();
  cmd->add_option("--model", options->model_path,
                  "Model file (.evnn, recurrent_detector); default: the paper network, random init")
      ->check(CLI::ExistingFile);
  cmd->add_option("--init-seed", options->init_seed, "Seed of the random init (without --model)")->capture_default_str();
  cmd->add_option("--seed", options->sim_seed, "Simulator seed (scene, trajectory, noise)")->capture_default_str();
  cmd->add_option("--window-events", options->window_events, "Events per window")->capture_default_str();
  cmd->add_option("--train-lanes", options->train_lanes, "Lanes (parallel sequences) of the training measurement")
      ->capture_default_str();
  cmd->add_option("--train-steps", options->train_steps, "Recurrent steps back-propagated in the training measurement")
      ->capture_default_str();
  cmd->add_flag("--no-dense", options->no_dense, "Skip the dense path");
  cmd->add_flag("--no-train", options->no_train, "Skip the training measurement");
  cmd->add_flag("--float-weights", options->float_weights,
                "Keep the head's float weights even for an fp16 model (the detector uses half copies)");
  cmd->add_flag("--portable-kernels", options->portable_kernels,
                "Use the portable Eigen kernels even where the AVX2/FMA ones are available");
  cmd->add_option("--kernels", options->kernels,
                  "Kernel set: widest (default: AVX-512 where the CPU has it, else AVX2/FMA, else portable), "
                  "avx512, avx2 or portable (a set the CPU lacks falls back to the widest below it)")
      ->check(CLI::IsMember({"widest", "avx512", "avx2", "portable"}));
  cmd->add_option("--json", options->json_path, "Also write the results as JSON to this file ('-' = stdout)");
  cmd->callback([options] { run_bench_detector(*options); });
}

}  // namespace evrace::tools
