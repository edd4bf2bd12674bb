#pragma once
// The paper's image-based controller (SPEC.md section 9) with what flying it needs, without DDS:
//   u_x = v_long;  u_y = k_lat (I_cx - c_x);  u_z = k_ver (I_cy - c_y)
// (c_x, c_y) the target gate's box centre in sensor pixels, (I_cx, I_cy) the image centre. The
// setpoint is a velocity in the body frame, ROS REP-103 FLU (x forward, y left, z up): a gate
// right of the centre (c_x > I_cx) gives u_y < 0 (right), a gate above it (c_y < I_cy, image rows
// grow down) gives u_z > 0 (up). Added beyond the paper: saturation per axis, a limit on how fast
// each axis may change (acceleration), a yaw rate toward the gate (k_yaw; 0 = off, as in
// the paper), and the failsafe:
//   - detections stale (no message for stale_after_s, a missed DDS deadline, the detector's
//     liveliness lost) -> Hover (zero velocity);
//   - no target for search_after_s, or a gate just passed (on_gate_passed) and no new target
//     yet -> Search (slow forward, yaw at search_yaw_rate): the next gate is rarely in view
//     right after a passage, and flying on at race speed meets the wall;
//   - no target for land_after_s -> Land (latched; the PX4 side sends the land command).
// Every input is checked: a target with a non-finite or out-of-image centre, or a time going
// backwards, is rejected and counted, never turned into a setpoint.

#include <cstdint>
#include <optional>
#include <string_view>

namespace evrace::controller {

struct ControlParams {
  double v_long = 1.0;             // [m/s] forward speed while tracking (the paper's 1 m/s)
  double k_lat = 0.01;             // [m/s per px] lateral gain
  double k_ver = 0.01;             // [m/s per px] vertical gain
  double max_lateral = 1.0;        // [m/s] |u_y| saturation
  double max_vertical = 0.5;       // [m/s] |u_z| saturation
  double max_accel = 2.0;          // [m/s^2] largest change of any axis per second
  double k_yaw = 0.005;            // [rad/s per px] yaw toward the gate, beyond the paper; 0 = the paper
  double max_yaw_rate = 1.0;       // [rad/s] |yaw rate| saturation
  double search_after_s = 1.0;     // [s] no target this long: search
  double search_speed = 0.3;       // [m/s] forward while searching
  double search_yaw_rate = 0.75;   // [rad/s] while searching (positive = counter-clockwise, FLU)
  double k_search_yaw = 1.5;       // [rad/s per rad] with a map's bearing (on_search_bearing):
                                   // search toward it, up to |search_yaw_rate|; 0 = ignore it
  double approach_speed = 1.0;     // [m/s] with a map's distance (on_gate_distance): forward speed
                                   // at most this within approach_distance_m of the gate; 0 = off
  double approach_fraction = 0.7;  // and at most this share of v_long (1 = only approach_speed)
  double approach_distance_m = 2.5;  // [m]
  double land_after_s = 10.0;      // [s] no target this long: land
  double stale_after_s = 0.25;     // [s] no detection message this long: hover
  uint32_t image_width = 240;      // [px] the sensor (I_cx = width / 2)
  uint32_t image_height = 180;     // [px] (I_cy = height / 2)
};

// Throws std::invalid_argument naming the field and the value (negative gains or limits, a
// land time before the search time, an empty image).
void validate(const ControlParams& params);

enum class Mode { Hover, Track, Search, Land };
std::string_view mode_name(Mode mode);  // "hover", "track", "search", "land"

struct Setpoint {
  int64_t t_ns = 0;
  Mode mode = Mode::Hover;
  double vx = 0, vy = 0, vz = 0;  // [m/s] body frame FLU
  double yaw_rate = 0;            // [rad/s] about z up
};

struct ControlCounters {
  uint64_t targets = 0;            // accepted target observations
  uint64_t rejected_targets = 0;   // non-finite, outside the image, or time going backwards
  uint64_t rejected_updates = 0;   // update() with a time before the previous one
};

class ImageBasedController {
 public:
  explicit ImageBasedController(const ControlParams& params);  // validate()s

  // A detection message arrived at t_ns (the detector is alive), with or without a target.
  void on_detections(int64_t t_ns);
  // The planner's target gate of the detections at t_ns: its box centre in sensor pixels.
  // Returns false (and counts it) when rejected.
  bool on_target(int64_t t_ns, double centre_x, double centre_y);
  // The planner's map puts the next gate bearing_rad right of the heading (beyond the paper):
  // searching turns toward it. Returns false (and counts it) for a non-finite value.
  bool on_search_bearing(int64_t t_ns, double bearing_rad);
  // The planner's map puts the next gate distance_m away (beyond the paper): within
  // approach_distance_m the drone flies at most approach_speed, so that it meets the gate and
  // the turn after it at the speed it can line up and stop at. False (counted) for bad values.
  bool on_gate_distance(int64_t t_ns, double distance_m);
  // The planner says the target gate is behind: search for the next one until a target comes.
  void on_gate_passed(int64_t t_ns);
  // The detector's liveliness was lost or a deadline missed: hover until detections come again.
  void on_detections_lost(int64_t t_ns);
  // The setpoint at now_ns (a clock of the same origin as the inputs), mode by the failsafe.
  Setpoint update(int64_t now_ns);

  const ControlCounters& counters() const { return counters_; }
  const ControlParams& params() const { return params_; }

 private:
  Setpoint command(int64_t now_ns) const;  // before the rate limits
  Setpoint limited(const Setpoint& wanted, int64_t now_ns) const;

  ControlParams params_;
  std::optional<int64_t> start_ns_;          // the first update: "no target yet" counts from here
  std::optional<int64_t> last_message_ns_;
  std::optional<int64_t> last_target_ns_;
  int64_t last_input_ns_ = INT64_MIN;
  double target_x_ = 0, target_y_ = 0;
  bool lost_ = false;
  bool landing_ = false;
  bool passed_ = false;  // a gate passed, no target since
  std::optional<double> search_bearing_;
  std::optional<double> gate_distance_;
  std::optional<Setpoint> last_;
  ControlCounters counters_;
};

}  // namespace evrace::controller
