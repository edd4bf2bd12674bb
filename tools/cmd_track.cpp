// `evrace track`: a race track's gates (the flight simulator's `track` param), and its gate map
// for the map-aided planner (params gate_map; PX4 NED, planner/gate_map.hpp).
#include <fmt/core.h>

#include <cmath>
#include <fstream>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>

#include "commands.hpp"
#include "evrace/flightsim/track.hpp"
#include "evrace/planner/gate_map.hpp"
#include "evrace/race/race_runner.hpp"

namespace evrace::tools {

namespace {

struct TrackOptions {
  std::string track = "paper";
  std::string map;
  double noise_m = 0.0;
  uint64_t seed = 1;
};

void run_track(const TrackOptions& o) {
  const flightsim::Track track = flightsim::track_by_name(o.track);
  const planner::GateMap map = race::track_gate_map(track, o.noise_m, o.seed);
  fmt::print("track {}: room {} x {} x {} m (ENU: x east, y north, z up), {} gates\n", track.name,
             track.room.length_m, track.room.width_m, track.room.height_m, track.gates.size());
  constexpr double kDeg = 180 / std::numbers::pi;
  fmt::print("  start ({:.2f}, {:.2f}, {:.2f}) m, yaw {:.1f} deg\n", track.start.x(), track.start.y(),
             track.start.z(), track.start_yaw * kDeg);
  for (size_t i = 0; i < track.gates.size(); ++i) {
    const sim::Gate& g = track.gates[i];
    fmt::print("  gate {}: centre ({:.2f}, {:.2f}, {:.2f}) m, normal yaw {:.1f} deg, opening {:.2f} m\n", i,
               g.centre.x(), g.centre.y(), g.centre.z(), g.yaw * kDeg, g.inner_m);
  }
  if (o.map.empty()) return;
  std::ofstream f(o.map);
  f << fmt::format("# `evrace track {} --map {}{}`\n", o.track, o.map,
                   o.noise_m > 0 ? fmt::format(" --noise-m {} --seed {}", o.noise_m, o.seed) : "")
    << planner::gate_map_yaml(map);
  if (!f) throw std::runtime_error(fmt::format("{}: cannot write", o.map));
  fmt::print("wrote the gate map (PX4 NED) to {}\n", o.map);
}

}  // namespace

void register_track(CLI::App& app) {
  auto o = std::make_shared<TrackOptions>();
  CLI::App* cmd = app.add_subcommand(
      "track", "A race track's gates, and its gate map for the map-aided planner (planner param gate_map)");
  cmd->add_option("track", o->track, "Track: 'paper' or 'random:SEED[:GATES]' (as flightsim's track param)")
      ->capture_default_str();
  cmd->add_option("--map", o->map, "Write the gate map (YAML, PX4 NED) here");
  cmd->add_option("--noise-m", o->noise_m, "Move each mapped gate by Gaussian noise of this much per axis [m]")
      ->check(CLI::Range(0.0, 5.0))->capture_default_str();
  cmd->add_option("--seed", o->seed, "Seed of the noise")->capture_default_str();
  cmd->callback([o] { run_track(*o); });
}

}  // namespace evrace::tools
