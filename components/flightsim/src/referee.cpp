#include "evrace/flightsim/referee.hpp"

#include <fmt/core.h>

#include <cmath>
#include <stdexcept>

namespace evrace::flightsim {

std::string_view outcome_name(RaceOutcome outcome) {
  switch (outcome) {
    case RaceOutcome::Flying: return "flying";
    case RaceOutcome::Finished: return "finished";
    case RaceOutcome::Crashed: return "crashed";
  }
  return "?";
}

Referee::Referee(const Track& track, const RefereeParams& params)
    : track_(track), params_(params) {
  if (track_.gates.empty()) throw std::invalid_argument("referee: the track has no gates");
  if (params_.laps < 1) throw std::invalid_argument(fmt::format("referee: laps {}", params_.laps));
  if (!(params_.drone_radius_m >= 0)) {
    throw std::invalid_argument(fmt::format("referee: drone_radius_m {}", params_.drone_radius_m));
  }
}

void Referee::crash(double t_s, std::string reason) {
  outcome_ = RaceOutcome::Crashed;
  crash_t_ = t_s;
  crash_reason_ = std::move(reason);
}

void Referee::update(double t_s, const Eigen::Vector3d& from, const Eigen::Vector3d& to,
                     bool racing) {
  if (outcome_ != RaceOutcome::Flying) return;
  const double r = params_.drone_radius_m;
  const sim::Room& room = track_.room;
  if (to.x() < r || to.y() < r || to.x() > room.length_m - r || to.y() > room.width_m - r) {
    return crash(t_s, fmt::format("hit a wall at ({:.2f}, {:.2f}, {:.2f}) m", to.x(), to.y(),
                                  to.z()));
  }
  if (to.z() > room.height_m - r) return crash(t_s, "hit the ceiling");
  if (racing && to.z() <= 0.0) return crash(t_s, "hit the floor while racing");

  for (size_t g = 0; g < track_.gates.size(); ++g) {
    const sim::Gate& gate = track_.gates[g];
    const Eigen::Vector3d n(std::cos(gate.yaw), std::sin(gate.yaw), 0);
    const double d0 = n.dot(from - gate.centre), d1 = n.dot(to - gate.centre);
    if ((d0 < 0) == (d1 < 0) || d0 == d1) continue;  // no crossing of the plane
    const Eigen::Vector3d x = from + (to - from) * (d0 / (d0 - d1));
    const double u = gate.lateral().dot(x - gate.centre);
    const double v = x.z() - gate.centre.z();
    const double inner = 0.5 * gate.inner_m, outer = 0.5 * gate.outer_m();
    const bool through = std::abs(u) <= inner - r && std::abs(v) <= inner - r;
    const bool on_frame = !through && std::abs(u) <= outer + r && std::abs(v) <= outer + r;
    // Legs: 0.1 m wide posts under the frame's outer edges, down to the floor.
    const bool on_leg = v < -outer && std::abs(u) >= outer - 0.1 - r && std::abs(u) <= outer + r;
    if (on_frame || on_leg) {
      return crash(t_s, fmt::format("hit gate {}'s {} ({:+.2f}, {:+.2f}) m from its centre", g,
                                    on_leg ? "leg" : "frame", u, v));
    }
    if (!through) continue;  // beside the gate
    GateCrossing c;
    c.gate = static_cast<int>(g);
    c.t_s = t_s;
    c.forward = d1 > d0;
    c.offset_u = u;
    c.offset_v = v;
    c.in_order = c.forward && c.gate == next_gate_;
    crossings_.push_back(c);
    if (!c.in_order) continue;
    ++in_order_;
    next_gate_ = (next_gate_ + 1) % gate_count();
    if (next_gate_ == 0 && ++laps_done_ >= params_.laps) {
      outcome_ = RaceOutcome::Finished;
      finish_t_ = t_s;
      return;
    }
  }
}

}  // namespace evrace::flightsim
