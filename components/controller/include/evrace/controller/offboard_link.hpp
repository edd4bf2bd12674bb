#pragma once
// The controller's side of PX4 offboard control, without DDS: what to send on /fmu/in/* each
// control tick, from the race phase and what PX4 reports on /fmu/out/*.
//   Arming:  heartbeat (offboard_control_mode, velocity) and zero-velocity setpoints for
//            preflight_s (PX4 needs the stream before it accepts offboard), then DO_SET_MODE
//            offboard and ARM, repeated every retry_s until vehicle_status shows both;
//   Takeoff: climb at takeoff_speed until the odometry's height reaches takeoff_height_m;
//   Racing:  the control law's body-frame (FLU) setpoint rotated to NED with the heading from
//            vehicle_odometry; yaw rate as yawspeed (about down: the sign flips);
//   Landing: NAV_LAND until PX4 is in AUTO_LAND; Landed once PX4 has disarmed on the ground.
// The heartbeat goes out on every tick in every phase (call tick() at >= 10 Hz; PX4 leaves
// offboard when it falls below 2 Hz).

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "evrace/controller/control_law.hpp"
#include "evrace/core/px4_interface.hpp"

namespace evrace::controller {

struct OffboardLinkParams {
  double preflight_s = 1.0;       // [s] heartbeat stream before asking for offboard
  double retry_s = 1.0;           // [s] between repeated mode / arm / land commands
  double takeoff_height_m = 1.5;  // [m] above the start
  double takeoff_speed = 1.0;     // [m/s] climb rate
  double odometry_timeout_s = 0.5;  // [s] older odometry: hover (no rotation to trust)
};

enum class FlightPhase { Idle, Arming, Takeoff, Racing, Landing, Landed };
std::string_view phase_name(FlightPhase phase);

struct OffboardOutputs {
  core::px4::OffboardControlMode heartbeat;
  core::px4::TrajectorySetpoint setpoint;
  std::vector<core::px4::VehicleCommand> commands;
};

// Body FLU velocity -> NED with the heading yaw_ned (from north, clockwise): the setpoint PX4
// flies. Roll and pitch are left out (a velocity in the heading frame, as PX4's body-frame
// velocity is understood for multicopters).
std::array<float, 3> flu_velocity_to_ned(double vx, double vy, double vz, double yaw_ned);
// Heading of an FRD->NED attitude quaternion (w, x, y, z).
double yaw_from_quaternion(const std::array<float, 4>& q);

class OffboardLink {
 public:
  explicit OffboardLink(const OffboardLinkParams& params = {});

  void on_odometry(const core::px4::VehicleOdometry& msg, uint64_t now_us);
  void on_status(const core::px4::VehicleStatus& msg);

  void start(uint64_t now_us);  // Idle -> Arming
  void land(uint64_t now_us);   // any airborne phase -> Landing

  // What to publish now. `body` is the control law's setpoint (used while Racing).
  OffboardOutputs tick(uint64_t now_us, const Setpoint& body);

  FlightPhase phase() const { return phase_; }
  std::optional<double> height_m() const;  // above the start, from the odometry
  uint64_t commands_sent() const { return commands_sent_; }

 private:
  core::px4::VehicleCommand command(uint64_t now_us, uint32_t id, float p1 = 0, float p2 = 0,
                                    float p3 = 0) const;
  bool due(uint64_t now_us);  // a retry is due (and note it)
  bool odometry_fresh(uint64_t now_us) const;

  OffboardLinkParams params_;
  FlightPhase phase_ = FlightPhase::Idle;
  uint64_t phase_since_us_ = 0;
  std::optional<uint64_t> last_command_us_;
  std::optional<core::px4::VehicleOdometry> odometry_;
  uint64_t odometry_at_us_ = 0;
  std::optional<float> start_down_m_;  // NED z at the first odometry (the start)
  core::px4::VehicleStatus status_;
  bool have_status_ = false;
  uint64_t commands_sent_ = 0;
};

}  // namespace evrace::controller
