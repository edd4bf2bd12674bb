#pragma once
// The paper's spin test (Table III) in the simulator, lockstep and deterministic: the drone hovers
// distance_m in front of one gate of the paper's type (inner 1.5 m, frame 0.2 m) at the gate's
// height and turns in place, yaw(t) = yaw0 + yaw_rate * t, with the DAVIS240 drone camera
// (flightsim::flight_camera_config(light)). yaw0 puts the gate just outside the view, on the side
// it enters from, so the first sweep is whole. The events are cut into windows (WindowAssembler)
// and EVERY window goes to the gate source (no TimedDetector: this measures detection, not the
// closed loop's latency).
//
// Success (ours; the paper gives no definition):
//   - a window's truth is the gate's box at the window's middle (events::window_truth, as
//     OracleGates takes it); the gate is "in view" in a window when that box lies entirely inside
//     the image (at least kSpinEdgeMarginPx from every edge, so not clipped) and is at
//     least kSpinMinTruthWidthPx wide;
//   - a presentation is one sweep of the gate through the view: a maximal run of consecutive
//     windows with the gate in view;
//   - it is detected when at least one of its windows has a detected box with IoU >= kSpinMinIoU
//     against that truth box;
//   - success_rate = detected / presentations (complete presentations only).
// The run ends when `presentations` presentations are complete or at the sim-time limit
// (time_limit_reached). Windows are judged once the camera has delivered the label tick after
// their end, so that a window's truth is always interpolated between two ticks.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "evrace/flightsim/track.hpp"
#include "evrace/race/gate_source.hpp"
#include "evrace/sim/simulator.hpp"

namespace evrace::race {

inline constexpr double kSpinMinIoU = 0.5;         // a hit: IoU >= this against the truth box
inline constexpr double kSpinEdgeMarginPx = 1.0;   // [px] truth box this far inside every edge
inline constexpr double kSpinMinTruthWidthPx = 8;  // [px] narrower truth boxes do not count

struct SpinConfig {
  double yaw_rate = 1.0;          // [rad/s] non-zero, |rate| in 0.05..20; > 0 turns left (CCW)
  double light = 1.0;             // light level, 1 = 100 % (0.01..2)
  double distance_m = 3.0;        // [m] drone to gate centre, 1..7 (the room is 16 x 10 m)
  double height_m = 1.5;          // [m] the gate centre's height (and the drone's), 1.0..3.0
  int presentations = 10;         // complete sweeps to see, 1..10000
  uint64_t seed = 1;              // the camera's noise (sim::SimConfig::seed)
  size_t window_events = 10'000;  // the detector's window
  double time_limit_s = 0;        // [s] sim time; 0 = (presentations + 1) turns + 2 s
  double pose_dt_s = 0.002;       // [s] poses fed to the camera (interpolated in between)
  SpinConfig();                   // camera = flightsim::flight_camera_config(light)
  // The camera (DAVIS240 drone camera); its light level and seed are set from `light` and
  // `seed` by run_spin_test.
  sim::SimConfig camera;
};

struct SpinPresentation {
  int index = 0;            // 0-based, in order
  double start_s = 0;       // middle of its first window [s of sim time]
  double end_s = 0;         // middle of its last window
  double yaw_start = 0;     // [rad] the drone's yaw at start_s, unwrapped
  uint32_t windows = 0;     // windows with the gate in view
  uint32_t hit_windows = 0; // of those, windows with a detected box of IoU >= kSpinMinIoU
  double best_iou = 0;      // best IoU of any detected box against the truth, over its windows
  double first_hit_s = -1;  // middle of the first hit window (-1: not detected)
  double mean_width_px = 0; // mean truth box width
  bool detected = false;
};

struct SpinResult {
  std::string gate_source;
  double yaw_rate = 0;
  double light = 0;
  int presentations = 0;    // complete presentations seen
  int detected = 0;
  double success_rate = 0;  // detected / presentations (0 when none)
  uint64_t windows = 0;     // every window, all run through the gate source
  uint64_t events = 0;
  uint64_t windows_in_view = 0;       // windows of the presentations
  uint64_t hit_windows = 0;           // of those, windows with a box of IoU >= kSpinMinIoU
  uint64_t windows_without_gate = 0;  // windows whose truth holds no box at all
  uint64_t false_windows = 0;         // of those, windows with at least one detected box
  uint64_t detected_boxes = 0;        // over all windows
  double sim_time_s = 0;
  bool time_limit_reached = false;    // ended by time_limit_s before `presentations`
  double time_limit_s = 0;            // the limit used
  double wall_s = 0;
  std::vector<SpinPresentation> details;
};

// Called after each complete presentation (and at the end) with the presentations done so far.
using SpinProgress = std::function<void(int presentations_done, double sim_time_s)>;

// The scene: the default room with one gate distance_m in front of the hover point (track.start
// at floor level; the drone hovers above it at height_m), the two centred in the room, the gate's
// normal towards the drone; public for tests and plots.
flightsim::Track spin_track(const SpinConfig& config);

// Throws std::invalid_argument naming the field for a bad configuration.
SpinResult run_spin_test(const SpinConfig& config, GateSource& gates, const SpinProgress& progress = {});

}  // namespace evrace::race
