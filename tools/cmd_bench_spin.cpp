// `evrace bench spin`: the paper's spin test (Table III) in the simulator: the drone turns in
// place in front of one gate at each yaw rate and light level, every window goes through the
// gate source, and a sweep of the gate through the view counts as detected when one of its
// windows has a box of IoU >= 0.5 (race/spin_test.hpp). Lockstep and deterministic; cells run in
// parallel (--jobs), each single-threaded; results do not depend on --jobs.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <map>
#include <mutex>
#include <optional>
#include <thread>

#include <fmt/core.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "evrace/race/spin_test.hpp"
#include "progress.hpp"
#include "race_setup.hpp"

namespace evrace::tools {

namespace {

struct BenchSpinOptions {
  std::vector<double> rates{0.5, 1, 2, 3};
  std::vector<double> lights{1, 0.7, 0.4, 0.1};
  int presentations = 10;
  std::string gates = "detector";
  std::string model;
  int threads = 1;
  unsigned jobs = 2;
  uint64_t seed = 1;
  double distance_m = 3.0;
  double height_m = 1.5;
  std::string json;
  bool progress = false;
  bool no_progress = false;
};

// Table III of the paper [%]; rows 0.5, 1, 2, 3 rad/s, columns light 100, 70, 40, 10 %.
std::optional<int> paper_rate(double rate, double light) {
  static const double kRates[] = {0.5, 1.0, 2.0, 3.0};
  static const double kLights[] = {1.0, 0.7, 0.4, 0.1};
  static const int kTable[4][4] = {{95, 100, 100, 70}, {100, 100, 80, 60}, {100, 100, 75, 20}, {80, 70, 62, 20}};
  for (int r = 0; r < 4; ++r) {
    for (int l = 0; l < 4; ++l) {
      if (std::fabs(kRates[r] - std::fabs(rate)) < 1e-9 && std::fabs(kLights[l] - light) < 1e-9) return kTable[r][l];
    }
  }
  return std::nullopt;
}

struct Cell {
  double rate = 0;
  double light = 0;
};

nlohmann::json spin_json(const race::SpinResult& r) {
  nlohmann::json j;
  j["gate_source"] = r.gate_source;
  j["yaw_rate"] = r.yaw_rate;
  j["light"] = r.light;
  j["presentations"] = r.presentations;
  j["detected"] = r.detected;
  j["success_rate"] = r.success_rate;
  j["windows"] = r.windows;
  j["events"] = r.events;
  j["windows_in_view"] = r.windows_in_view;
  j["hit_windows"] = r.hit_windows;
  j["windows_without_gate"] = r.windows_without_gate;
  j["false_windows"] = r.false_windows;
  j["detected_boxes"] = r.detected_boxes;
  j["sim_time_s"] = r.sim_time_s;
  j["time_limit_reached"] = r.time_limit_reached;
  j["time_limit_s"] = r.time_limit_s;
  j["wall_s"] = r.wall_s;
  nlohmann::json details = nlohmann::json::array();
  for (const race::SpinPresentation& p : r.details) {
    details.push_back({{"index", p.index}, {"start_s", p.start_s}, {"end_s", p.end_s}, {"yaw_start", p.yaw_start},
                       {"windows", p.windows}, {"hit_windows", p.hit_windows}, {"best_iou", p.best_iou},
                       {"first_hit_s", p.first_hit_s}, {"mean_width_px", p.mean_width_px}, {"detected", p.detected}});
  }
  j["presentation_details"] = details;
  return j;
}

void run(const BenchSpinOptions& o) {
  std::vector<Cell> cells;
  for (double rate : o.rates) {
    for (double light : o.lights) cells.push_back({rate, light});
  }
  // Slow spins take longest (a turn per presentation): start them first.
  std::vector<size_t> order(cells.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return std::fabs(cells[a].rate) < std::fabs(cells[b].rate); });

  const auto wall0 = std::chrono::steady_clock::now();
  std::vector<race::SpinResult> results(cells.size());
  std::atomic<size_t> next{0};
  std::mutex print;
  std::exception_ptr failure;
  std::string description;
  ProgressBar bar("bench spin", cells.size() * static_cast<uint64_t>(o.presentations), ProgressBar::Unit::Items,
                  progress_mode(o.progress, o.no_progress), stderr, "presentations");
  std::vector<int> shown(cells.size(), 0);  // presentations done per cell, for the bar
  uint64_t shown_total = 0;
  auto worker = [&] {
    try {
      GateSourceFactory factory(GateSourceChoice{o.gates, o.model, o.threads});  // the model, once per worker
      {
        std::lock_guard lock(print);
        if (description.empty()) description = factory.description();
      }
      for (size_t k; (k = next++) < cells.size();) {
        const size_t i = order[k];
        race::SpinConfig c;
        c.yaw_rate = cells[i].rate;
        c.light = cells[i].light;
        c.presentations = o.presentations;
        c.seed = o.seed;
        c.distance_m = o.distance_m;
        c.height_m = o.height_m;
        const std::unique_ptr<race::GateSource> source = factory.make();
        results[i] = race::run_spin_test(c, *source, [&](int done, double) {
          std::lock_guard lock(print);
          shown_total += static_cast<uint64_t>(std::max(0, done - shown[i]));
          shown[i] = std::max(shown[i], done);
          bar.update(shown_total);
        });
        std::lock_guard lock(print);
        // A cell that hit its time limit: count its missing presentations as done for the bar.
        shown_total += static_cast<uint64_t>(o.presentations - shown[i]);
        shown[i] = o.presentations;
        bar.update(shown_total);
      }
    } catch (...) {
      std::lock_guard lock(print);
      if (!failure) failure = std::current_exception();
      next = cells.size();
    }
  };
  std::vector<std::thread> threads;
  const unsigned workers = std::min<unsigned>(std::max(1u, o.jobs), static_cast<unsigned>(cells.size()));
  for (unsigned t = 0; t < workers; ++t) threads.emplace_back(worker);
  for (auto& t : threads) t.join();
  bar.finish();
  if (failure) std::rethrow_exception(failure);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();

  std::vector<double> rates, lights;  // in the order given, without repeats
  for (const Cell& c : cells) {
    if (std::find(rates.begin(), rates.end(), c.rate) == rates.end()) rates.push_back(c.rate);
    if (std::find(lights.begin(), lights.end(), c.light) == lights.end()) lights.push_back(c.light);
  }
  auto result_of = [&](double rate, double light) -> const race::SpinResult& {
    for (size_t i = 0; i < cells.size(); ++i) {
      if (cells[i].rate == rate && cells[i].light == light) return results[i];
    }
    throw std::logic_error("bench spin: missing cell");
  };

  fmt::print("bench spin: {}; gate {} m ahead at {} m, {} presentations per cell, seed {}, lockstep\n", description,
             o.distance_m, o.height_m, o.presentations, o.seed);
  fmt::print("success rate of gate detection [%], ours (detected/presentations) | the paper's Table III\n\n");
  std::string header = "| yaw rate |", rule = "|---|";
  for (double l : lights) {
    header += fmt::format(" {:.0f} % ours | paper |", 100 * l);
    rule += "---|---|";
  }
  fmt::print("{}\n{}\n", header, rule);
  bool any_limit = false;
  for (double r : rates) {
    std::string row = fmt::format("| {:.1f} rad/s |", r);
    for (double l : lights) {
      const race::SpinResult& s = result_of(r, l);
      any_limit |= s.time_limit_reached;
      const std::optional<int> paper = paper_rate(r, l);
      row += fmt::format(" {:.0f} ({}/{}){} | {} |", 100 * s.success_rate, s.detected, s.presentations,
                         s.time_limit_reached ? "*" : "", paper ? fmt::format("{}", *paper) : std::string("-"));
    }
    fmt::print("{}\n", row);
  }
  fmt::print("\nSuccess: a presentation is one sweep of the gate through the view (consecutive windows whose truth box "
             "at the window's middle lies wholly inside the image, >= {:.0f} px wide); it is detected when one of its "
             "windows has a box of IoU >= {} with that truth.\n",
             race::kSpinMinTruthWidthPx, race::kSpinMinIoU);
  if (any_limit) fmt::print("* the sim-time limit ended the cell before {} presentations\n", o.presentations);

  fmt::print("\nper cell: windows; hit: windows with the gate in view that had a box of IoU >= {} (%); false: windows "
             "without the gate that had a box; sim and wall time\n\n",
             race::kSpinMinIoU);
  header = "| yaw rate |";
  rule = "|---|";
  for (double l : lights) {
    header += fmt::format(" {:.0f} % |", 100 * l);
    rule += "---|";
  }
  fmt::print("{}\n{}\n", header, rule);
  uint64_t windows = 0;
  for (double r : rates) {
    std::string row = fmt::format("| {:.1f} rad/s |", r);
    for (double l : lights) {
      const race::SpinResult& s = result_of(r, l);
      windows += s.windows;
      const double hit = s.windows_in_view ? 100.0 * static_cast<double>(s.hit_windows) / static_cast<double>(s.windows_in_view) : 0.0;
      row += fmt::format(" {}, hit {:.1f} % of {}, {} false, {:.1f} s sim, {:.0f} s wall |", s.windows, hit,
                         s.windows_in_view, s.false_windows, s.sim_time_s, s.wall_s);
    }
    fmt::print("{}\n", row);
  }
  fmt::print("\n{} windows in {:.0f} s wall ({} jobs)\n", windows, wall_s, workers);

  if (!o.json.empty()) {
    nlohmann::json all;
    all["gates"] = o.gates;
    all["description"] = description;
    all["presentations"] = o.presentations;
    all["seed"] = o.seed;
    all["distance_m"] = o.distance_m;
    all["height_m"] = o.height_m;
    all["wall_s"] = wall_s;
    nlohmann::json list = nlohmann::json::array();
    for (size_t i = 0; i < cells.size(); ++i) {
      nlohmann::json j = spin_json(results[i]);
      const std::optional<int> paper = paper_rate(cells[i].rate, cells[i].light);
      if (paper) j["paper_success_percent"] = *paper;
      list.push_back(j);
    }
    all["cells"] = list;
    std::ofstream f(o.json);
    f << all.dump(1) << "\n";
    if (!f) throw std::runtime_error(fmt::format("{}: cannot write", o.json));
  }
}

}  // namespace

void register_bench_spin(CLI::App& bench) {
  auto o = std::make_shared<BenchSpinOptions>();
  CLI::App* cmd = bench.add_subcommand(
      "spin", "The paper's spin test (Table III): gate detection while turning in place, by yaw rate and light");
  cmd->add_option("--rates", o->rates, "Yaw rates [rad/s] (> 0 turns left)")->delimiter(',')->capture_default_str();
  cmd->add_option("--lights", o->lights, "Light levels (1 = 100 %)")->delimiter(',')
      ->check(CLI::Range(0.01, 2.0))->capture_default_str();
  cmd->add_option("--presentations", o->presentations, "Sweeps of the gate through the view per cell")
      ->check(CLI::Range(1, 10000))->capture_default_str();
  cmd->add_option("--gates", o->gates, "Gate source: detector, oracle")->check(CLI::IsMember({"detector", "oracle"}))
      ->capture_default_str();
  cmd->add_option("--model", o->model, "Model file (default: the shipped one)");
  cmd->add_option("--threads", o->threads, "Threads per detector")->check(CLI::Range(1, 256))->capture_default_str();
  cmd->add_option("-j,--jobs", o->jobs, "Cells in parallel (each worker loads the model once)")
      ->check(CLI::Range(1, 256))->capture_default_str();
  cmd->add_option("--seed", o->seed, "The camera's noise seed (every cell)")->capture_default_str();
  cmd->add_option("--distance", o->distance_m, "Drone to gate [m]")->check(CLI::Range(2.5, 7.0))->capture_default_str();
  cmd->add_option("--height", o->height_m, "Gate centre (and drone) height [m]")->check(CLI::Range(1.0, 3.0))
      ->capture_default_str();
  cmd->add_option("--json", o->json, "Write every cell's result (per presentation) here");
  cmd->add_flag("--progress", o->progress, "Show the progress bar even when stderr is not a terminal");
  cmd->add_flag("--no-progress", o->no_progress, "Never show the progress bar");
  cmd->callback([o] {
    for (double r : o->rates) {
      if (!(std::fabs(r) >= 0.05 && std::fabs(r) <= 20)) {
        throw std::invalid_argument(fmt::format("--rates {}: |rate| must be in 0.05..20 rad/s", r));
      }
    }
    run(*o);
  });
}

}  // namespace evrace::tools
