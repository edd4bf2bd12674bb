#include "evrace/flightsim/track.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace evrace::flightsim {

namespace {

// Each gate faces the previous one (its normal along the straight line from the previous gate):
// the image-based controller steers toward the opening's centre, not onto the gate's normal, so
// a gate met at a steep angle leaves no room to pass. The turn happens after each gate.
void face_previous_gates(std::vector<sim::Gate>& gates) {
  if (gates.size() < 2) return;
  for (size_t g = 0; g < gates.size(); ++g) {
    const Eigen::Vector3d d = gates[g].centre - gates[(g + gates.size() - 1) % gates.size()].centre;
    gates[g].yaw = std::atan2(d.y(), d.x());
  }
}

// The start: `distance` before gate 0 against its normal (at most 60 % of the way back to the
// previous gate), shortened to stay inside the walls.
void place_start(Track& t, double distance) {
  const sim::Gate& g = t.gates.front();
  const Eigen::Vector3d normal(std::cos(g.yaw), std::sin(g.yaw), 0);
  if (t.gates.size() > 1) {
    const Eigen::Vector3d back = g.centre - t.gates.back().centre;
    distance = std::min(distance, 0.6 * back.head<2>().norm());
  }
  constexpr double kMargin = 0.8;
  for (double d = distance; d >= 1.0; d -= 0.25) {
    const Eigen::Vector3d p = g.centre - d * normal;
    if (p.x() > kMargin && p.x() < t.room.length_m - kMargin && p.y() > kMargin &&
        p.y() < t.room.width_m - kMargin) {
      t.start = Eigen::Vector3d(p.x(), p.y(), 0);
      t.start_yaw = g.yaw;
      return;
    }
  }
  throw std::invalid_argument(
      fmt::format("track {}: no start position 1 m or more before gate 0 inside the room", t.name));
}

sim::Gate gate_at(double x, double y, double z) {
  sim::Gate g;
  g.centre = Eigen::Vector3d(x, y, z);
  return g;
}

}  // namespace

Track paper_track() {
  Track t;
  t.name = "paper";
  t.room = sim::Room{};  // 16 x 10 x 4 m
  // A counter-clockwise loop of 4.6 to 7.6 m legs; opening centres at 1.4 to 2.0 m.
  t.gates = {gate_at(6.0, 2.0, 1.4), gate_at(13.0, 4.5, 1.9), gate_at(9.5, 8.0, 1.6),
             gate_at(3.0, 5.5, 2.0)};
  face_previous_gates(t.gates);
  place_start(t, 3.0);
  return t;
}

Track random_track(uint64_t seed, int count, double start_distance_m) {
  if (count < 1 || count > 32) {
    throw std::invalid_argument(fmt::format("random track: gate count {} is not in 1..32", count));
  }
  Track t;
  t.name = fmt::format("random:{}:{}", seed, count);
  sim::GateLayoutConfig layout;
  layout.count = count;
  layout.yaw_jitter_rad = 0;
  t.gates = sim::random_gate_layout(t.room, layout, seed);
  face_previous_gates(t.gates);
  place_start(t, start_distance_m);
  return t;
}

Track track_by_name(const std::string& name) {
  if (name == "paper") return paper_track();
  unsigned long long seed = 0;
  int count = 4;
  char tail = 0;
  const int n = std::sscanf(name.c_str(), "random:%llu:%d%c", &seed, &count, &tail);
  if (name.rfind("random:", 0) == 0 && (n == 1 || n == 2)) return random_track(seed, count);
  throw std::invalid_argument(fmt::format(
      "track '{}' is not known (use 'paper', 'random:<seed>' or 'random:<seed>:<gates>')", name));
}

}  // namespace evrace::flightsim
