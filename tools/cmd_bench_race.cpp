// `evrace bench race`: many lockstep races (random 4-gate tracks from a seed, at several speeds,
// with the detector and with the oracle) and how many gates and laps each got through: the
// closed loop's figure of merit, with perception (detector vs oracle) told apart from control.
// Races run in parallel (--jobs), each single-threaded; results do not depend on --jobs.
// Planners: "reactive" (the paper's) and "map" (given the track's gate map, with --map-noise-m).
#include <algorithm>
#include <atomic>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>
#include <tuple>

#include <fmt/core.h>

#include "commands.hpp"
#include "evrace/controller/controller_params.hpp"
#include "evrace/flightsim/flight_camera.hpp"
#include "race_setup.hpp"

namespace evrace::tools {

namespace {

struct BenchRaceOptions {
  int tracks = 20;
  uint64_t seed = 1;
  std::vector<double> speeds{1, 2, 3};
  std::vector<std::string> gates{"oracle", "detector"};
  std::vector<std::string> planners{"reactive", "map"};
  double map_noise_m = 0.0;
  std::string model;
  double light = 1.0;
  int laps = 1;
  unsigned jobs = 2;
  std::string json;
  std::vector<std::string> controller_overrides;  // key:=value, as `evrace race -p`
};

struct Job {
  std::string gates;
  std::string planner;
  double speed = 0;
  int track = 0;
};

struct Tally {
  int races = 0, gates_in_order = 0, gates_total = 0, finished = 0, crashed = 0;
  double race_time_s = 0;
  double wall_s = 0;
};

void run(const BenchRaceOptions& o) {
  std::vector<Job> jobs;
  for (const std::string& g : o.gates) {
    for (const std::string& p : o.planners) {
      for (double v : o.speeds) {
        for (int k = 0; k < o.tracks; ++k) jobs.push_back({g, p, v, k});
      }
    }
  }
  // The controller's params (its defaults and the overrides, checked once); v_long per job.
  const controller::ControlParams control = controller::load_controller_params("", o.controller_overrides);
  std::vector<race::RaceResult> results(jobs.size());
  std::atomic<size_t> next{0}, done{0};
  std::mutex print;
  std::exception_ptr failure;
  auto worker = [&] {
    try {
      std::map<std::string, GateSourceFactory> factories;  // each model loaded once per worker
      for (size_t i; (i = next++) < jobs.size();) {
        const Job& j = jobs[i];
        auto factory = factories.find(j.gates);
        if (factory == factories.end()) {
          factory = factories.try_emplace(j.gates, GateSourceChoice{j.gates, o.model, 1}).first;
        }
        race::RaceConfig c;
        c.track = flightsim::random_track(o.seed + static_cast<uint64_t>(j.track));
        c.laps = o.laps;
        c.control = control;
        c.control.v_long = j.speed;
        c.camera = flightsim::flight_camera_config(o.light);
        c.time_limit_s = 30.0 + 60.0 * o.laps / j.speed;
        c.gate_map = j.planner == "map";
        c.map_noise_m = o.map_noise_m;
        c.map_noise_seed = c.track.gates.size() * 1000 + static_cast<uint64_t>(j.track);
        const std::unique_ptr<race::GateSource> source = factory->second.make();
        results[i] = race::run_race(c, *source);
        std::lock_guard lock(print);
        fmt::print(stderr, "\r  {}/{} races", ++done, jobs.size());
      }
    } catch (...) {
      std::lock_guard lock(print);
      if (!failure) failure = std::current_exception();
      next = jobs.size();
    }
  };
  std::vector<std::thread> threads;
  for (unsigned t = 0; t < std::max(1u, o.jobs); ++t) threads.emplace_back(worker);
  for (auto& t : threads) t.join();
  fmt::print(stderr, "\n");
  if (failure) std::rethrow_exception(failure);

  std::map<std::tuple<std::string, std::string, double>, Tally> tally;
  nlohmann::json all = nlohmann::json::array();
  for (size_t i = 0; i < jobs.size(); ++i) {
    const race::RaceResult& r = results[i];
    Tally& t = tally[{jobs[i].gates, jobs[i].planner, jobs[i].speed}];
    ++t.races;
    t.gates_in_order += r.gates_in_order;
    t.gates_total += r.gates_total;
    t.finished += r.end == race::RaceEnd::Finished;
    t.crashed += r.end == race::RaceEnd::Crashed;
    t.race_time_s += r.race_time_s;
    t.wall_s += r.wall_s;
    nlohmann::json j = race_json(r);
    j.erase("decisions");
    j["speed"] = jobs[i].speed;
    j["planner"] = jobs[i].planner;
    j["track_seed"] = o.seed + static_cast<uint64_t>(jobs[i].track);
    all.push_back(j);
  }
  fmt::print("bench race: {} random 4-gate tracks (seeds {}..{}), {} lap{}, light {:.0f} %, lockstep\n",
             o.tracks, o.seed, o.seed + static_cast<uint64_t>(o.tracks) - 1, o.laps, o.laps == 1 ? "" : "s",
             100 * o.light);
  if (std::count(o.planners.begin(), o.planners.end(), "map")) {
    fmt::print("map: the track's gates, noise {} m per axis\n", o.map_noise_m);
  }
  fmt::print("| gates from | planner | speed [m/s] | gates passed in order | laps finished | crashes | mean lap [s] | wall per race [s] |\n");
  fmt::print("|---|---|---|---|---|---|---|---|\n");
  for (const auto& [key, t] : tally) {
    fmt::print("| {} | {} | {:.1f} | {}/{} ({:.1f} %) | {}/{} | {} | {} | {:.1f} |\n", std::get<0>(key),
               std::get<1>(key), std::get<2>(key),
               t.gates_in_order, t.gates_total, 100.0 * t.gates_in_order / std::max(1, t.gates_total), t.finished,
               t.races, t.crashed,
               t.finished ? fmt::format("{:.1f}", t.race_time_s / t.finished / o.laps) : std::string("-"),
               t.wall_s / t.races);
  }
  if (!o.json.empty()) {
    std::ofstream f(o.json);
    f << all.dump(1) << "\n";
    if (!f) throw std::runtime_error(fmt::format("{}: cannot write", o.json));
  }
}

}  // namespace

void register_bench_race(CLI::App& bench) {
  auto o = std::make_shared<BenchRaceOptions>();
  CLI::App* cmd = bench.add_subcommand(
      "race", "Lockstep races on random tracks at several speeds, detector vs oracle: gates passed, laps, crashes");
  cmd->add_option("--tracks", o->tracks, "Random 4-gate tracks")->check(CLI::Range(1, 10000))->capture_default_str();
  cmd->add_option("--seed", o->seed, "Seed of the first track (track k: seed + k)")->capture_default_str();
  cmd->add_option("--speeds", o->speeds, "Forward speeds v_long [m/s]")->delimiter(',')->capture_default_str();
  cmd->add_option("--gates", o->gates, "Gate sources: detector, oracle")->delimiter(',')
      ->check(CLI::IsMember({"detector", "oracle"}))->capture_default_str();
  cmd->add_option("--planners", o->planners, "Planners: reactive (the paper's), map (given the track's gate map)")
      ->delimiter(',')->check(CLI::IsMember({"reactive", "map"}))->capture_default_str();
  cmd->add_option("--map-noise-m", o->map_noise_m, "Gate map error: Gaussian, per axis [m]")
      ->check(CLI::Range(0.0, 5.0))->capture_default_str();
  cmd->add_option("--model", o->model, "Model file (default: the shipped one)");
  cmd->add_option("--light", o->light, "Light level (1 = 100 %)")->check(CLI::Range(0.01, 2.0))->capture_default_str();
  cmd->add_option("--laps", o->laps, "Laps per race")->check(CLI::Range(1, 100))->capture_default_str();
  cmd->add_option("-j,--jobs", o->jobs, "Races in parallel")->check(CLI::Range(1, 256))->capture_default_str();
  cmd->add_option("--json", o->json, "Write every race's summary here");
  cmd->add_option("-p,--param", o->controller_overrides, "Controller override key:=value (repeatable; v_long comes from --speeds)");
  cmd->callback([o] { run(*o); });
}

}  // namespace evrace::tools
