#pragma once
// Race tracks: a room, its gates in race order (each passed along its normal, (cos yaw, sin yaw)),
// and where the drone starts (on the floor, facing the first gate). Every gate faces the previous
// one (normal along the line from it): an image-based controller aims at the opening's centre
// and cannot line up with a gate met at a steep angle; the drone turns after each gate.
//   - "paper": 4 gates at different heights in a loop, like the paper's flight test (SPEC.md
//     section 9: 4 square gates, inner 1.5 m, different heights); the layout itself is evrace's;
//   - random: the simulator's random loop layout (sim::random_gate_layout, counter-clockwise)
//     from a seed, gates turned to face the previous one.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "evrace/sim/scene.hpp"

namespace evrace::flightsim {

struct Track {
  std::string name;
  sim::Room room;
  std::vector<sim::Gate> gates;  // race order
  Eigen::Vector3d start = Eigen::Vector3d::Zero();  // [m] on the floor
  double start_yaw = 0;                             // [rad] facing gate 0
};

Track paper_track();
// count gates (1..32) in the default room; throws std::invalid_argument when they cannot be
// placed. The start is start_distance_m before gate 0 (shortened to stay 0.8 m inside the walls).
Track random_track(uint64_t seed, int count = 4, double start_distance_m = 3.5);
// "paper" or "random:<seed>" (optionally "random:<seed>:<gates>"); throws std::invalid_argument
// naming the text.
Track track_by_name(const std::string& name);

}  // namespace evrace::flightsim
