#pragma once
// A whole race in one process, in lockstep sim time: the flight simulator (PX4 emulator,
// velocity-loop multicopter, event camera, referee) and the stack (windows -> gate source ->
// planner -> image-based controller -> PX4 offboard link) advanced together, without DDS.
// Deterministic: the same configuration and gate source give the same flight, bit for bit
// (the detector's latency is modelled by DetectorTiming, not measured).
// The stack is race_stack.hpp's RaceStack.
// Per physics step (physics_dt_s): PX4 emulator -> multicopter -> camera pose -> referee; the
// camera runs lookahead_ns behind (it needs poses ahead of the events it makes), completed
// windows go to the timed detector, its results to the planner and the controller as they are
// delivered. Per control tick (control_rate_hz): odometry and status to the link, the control
// law's setpoint, the link's heartbeat, setpoint and commands to the PX4 emulator.

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "evrace/controller/control_law.hpp"
#include "evrace/controller/offboard_link.hpp"
#include "evrace/flightsim/multicopter.hpp"
#include "evrace/flightsim/px4_emulator.hpp"
#include "evrace/flightsim/referee.hpp"
#include "evrace/flightsim/track.hpp"
#include "evrace/planner/race_planner.hpp"
#include "evrace/race/gate_source.hpp"
#include "evrace/race/race_stack.hpp"
#include "evrace/sim/simulator.hpp"

namespace evrace::race {

struct RaceConfig {
  flightsim::Track track;
  int laps = 1;
  double time_limit_s = 120;      // [s] of sim time; then the race is "timeout"
  double physics_dt_s = 0.002;    // [s]
  double control_rate_hz = 50;    // [Hz] control law, offboard heartbeat and setpoints
  size_t window_events = 10'000;  // the detector's window
  bool land_after_finish = false; // fly on until landed after the last gate (demo); else stop
  double path_sample_hz = 20;     // [Hz] of the recorded path
  // The planner holds a close gate that left the view for hold_distance_m / v_long seconds (the
  // distance from losing sight of it to being through it, the paper's "last second" at 1 m/s
  // and ~1 m), then reports it passed and the controller searches for the next one.
  double hold_distance_m = 1.2;
  // Map-aided planning (beyond the paper; planner/gate_map.hpp): the planner is given the
  // track's gates, each moved by Gaussian noise of map_noise_m per axis (and its yaw by
  // 0.2 rad per metre of that), from map_noise_seed.
  bool gate_map = false;
  double map_noise_m = 0.0;
  uint64_t map_noise_seed = 1;
  flightsim::VelocityLoopParams vehicle;
  flightsim::Px4EmulatorParams px4;
  flightsim::RefereeParams referee;  // laps is taken from `laps`
  sim::SimConfig camera;             // flightsim::flight_camera_config() by default
  controller::ControlParams control;
  controller::OffboardLinkParams link;
  planner::PlannerParams planner;    // gate_count, laps and the image from the track and camera
  DetectorTiming timing;
  RaceConfig();
};

struct PathSample {
  double t_s = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double yaw = 0;
  double speed = 0;
  controller::FlightPhase phase = controller::FlightPhase::Idle;
  planner::TargetState target = planner::TargetState::Searching;
  controller::Mode mode = controller::Mode::Hover;
};

struct DecisionSample {  // the planner's decision on one window, as it was delivered
  double t_s = 0;          // delivered (sim time)
  double window_s = 0;     // the window's last event
  planner::TargetState state = planner::TargetState::Searching;
  std::optional<planner::GateBox> target;
  uint32_t detections = 0;
};

struct RaceStatusLine {  // for a live status line
  double t_s = 0;
  int gates_passed = 0;  // the referee's, in order
  int gates_total = 0;
  double speed = 0;
  double windows_per_s = 0;
  controller::FlightPhase phase = controller::FlightPhase::Idle;
};

enum class RaceEnd { Finished, Crashed, Timeout, Landed };  // Landed: the failsafe landed it
std::string_view race_end_name(RaceEnd end);  // "finished", "crashed", "timeout", "landed"

struct RaceResult {
  std::string track;
  std::string gate_source;
  RaceEnd end = RaceEnd::Timeout;
  std::string reason;               // crash reason or failsafe
  int gates_in_order = 0;           // the referee's
  int gates_total = 0;              // gates x laps
  int laps_done = 0;
  double sim_time_s = 0;
  double race_time_s = 0;           // from the start of Racing to the finish (0 if not finished)
  double wall_s = 0;
  std::vector<flightsim::GateCrossing> crossings;
  std::vector<PathSample> path;
  std::vector<DecisionSample> decisions;
  uint64_t events = 0;
  uint64_t windows = 0;
  uint64_t windows_run = 0;
  uint64_t windows_skipped = 0;
  uint64_t windows_with_target = 0;  // planner Tracking
  planner::PlannerCounters planner;
  controller::ControlCounters control;
  flightsim::Px4Counters px4;
  uint32_t planner_gates_passed = 0;  // what the stack believes
};

using RaceProgress = std::function<void(const RaceStatusLine&)>;

class RaceCapture;  // race_capture.hpp: the stack's inputs and outputs, e.g. into a bag

// The stack a race flies: the planner with the track's gate count, the laps, the camera's image
// and hold_s = hold_distance_m / v_long; the law with the camera's image. (A capture's replay
// needs the same.)
StackConfig race_stack_config(const RaceConfig& config);
// The track's gates as a planner's map (PX4 NED), with the noise described at RaceConfig.
planner::GateMap track_gate_map(const flightsim::Track& track, double noise_m = 0.0, uint64_t seed = 1);

// Throws std::invalid_argument for a bad configuration (naming the field).
RaceResult run_race(const RaceConfig& config, GateSource& gates, const RaceProgress& progress = {},
                    RaceCapture* capture = nullptr);

}  // namespace evrace::race
