#pragma once
// The race's ground truth, from the drone's true path (not from what the stack believes):
//   - a gate is passed when the path crosses its plane inside the inner square shrunk by the
//     drone's radius, in the gate's direction (its normal);
//   - the drone crashes when it crosses a gate's plane on the frame (inside the outer square
//     grown by the radius but not through the opening) or on a leg, touches the floor while
//     racing, or comes within its radius of a wall or the ceiling;
//   - passages count in order: gate k after gate k-1, a lap after the last gate; other crossings
//     (a wrong gate, the wrong direction) are recorded but do not advance the race.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "evrace/flightsim/track.hpp"

namespace evrace::flightsim {

struct RefereeParams {
  double drone_radius_m = 0.25;  // the paper's drone: 0.5 m tip to tip
  int laps = 1;                  // the race ends after this many laps
};

struct GateCrossing {
  int gate = -1;
  double t_s = 0;
  bool in_order = false;   // the next gate, in its direction
  bool forward = true;     // along the gate's normal
  double offset_u = 0;     // [m] crossing point from the opening's centre, along the bars
  double offset_v = 0;     // [m] and up
};

enum class RaceOutcome { Flying, Finished, Crashed };

class Referee {
 public:
  Referee(const Track& track, const RefereeParams& params);

  // The drone moved from `from` to `to`, arriving at t_s; `racing` false while taking off or
  // landing (the floor is allowed then). Does nothing once finished or crashed.
  void update(double t_s, const Eigen::Vector3d& from, const Eigen::Vector3d& to, bool racing);

  RaceOutcome outcome() const { return outcome_; }
  const std::string& crash_reason() const { return crash_reason_; }
  std::optional<double> crash_time_s() const { return crash_t_; }
  std::optional<double> finish_time_s() const { return finish_t_; }
  const std::vector<GateCrossing>& crossings() const { return crossings_; }
  int gates_in_order() const { return in_order_; }  // over all laps
  int next_gate() const { return next_gate_; }
  int laps_done() const { return laps_done_; }
  int gate_count() const { return static_cast<int>(track_.gates.size()); }

 private:
  void crash(double t_s, std::string reason);

  Track track_;
  RefereeParams params_;
  RaceOutcome outcome_ = RaceOutcome::Flying;
  std::string crash_reason_;
  std::optional<double> crash_t_, finish_t_;
  std::vector<GateCrossing> crossings_;
  int in_order_ = 0;
  int next_gate_ = 0;
  int laps_done_ = 0;
};

std::string_view outcome_name(RaceOutcome outcome);  // "flying", "finished", "crashed"

}  // namespace evrace::flightsim
