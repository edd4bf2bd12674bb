#pragma once
// The stack's side of a race, without DDS and without a clock of its own: the planner, the
// image-based control law and the PX4 offboard link, driven by timed inputs. The lockstep race
// (race_runner) and the capture replay (race_capture) both fly it, so a replayed capture goes
// through exactly the code that made it.
//   on_detections: one window's boxes, delivered at t_ns -> planner -> law inputs
//   tick:          PX4's latest odometry and status -> law setpoint -> link outputs (/fmu/in/*)
//                  (and, with a gate map, the odometry -> the planner's pose)

#include <cstdint>
#include <span>
#include <string>

#include "evrace/controller/control_law.hpp"
#include "evrace/controller/offboard_link.hpp"
#include "evrace/core/px4_interface.hpp"
#include "evrace/planner/race_planner.hpp"

namespace evrace::race {

struct StackConfig {
  planner::PlannerParams planner;
  controller::ControlParams control;
  controller::OffboardLinkParams link;
  bool land_after_finish = false;  // land once the planner believes every lap flown
  planner::GateMap gate_map;       // empty: the paper's reactive planner; else map-aided
};

class RaceStack {
 public:
  explicit RaceStack(const StackConfig& config);  // throws std::invalid_argument on bad params

  void start(int64_t t_ns) { link_.start(to_us(t_ns)); }
  void land(int64_t t_ns) { link_.land(to_us(t_ns)); }

  // The detector's boxes for the window whose last event is at window_ns, delivered at t_ns.
  planner::TargetDecision on_detections(int64_t t_ns, int64_t window_ns,
                                        std::span<const planner::GateBox> boxes);
  // One control tick at t_ns with what PX4 reports now.
  controller::OffboardOutputs tick(int64_t t_ns, const core::px4::VehicleOdometry& odometry,
                                   const core::px4::VehicleStatus& status);

  controller::FlightPhase phase() const { return link_.phase(); }
  const controller::Setpoint& setpoint() const { return setpoint_; }
  const planner::RacePlanner& planner() const { return planner_; }
  const controller::ImageBasedController& control() const { return control_; }
  // Why the stack landed on its own ("" when it did not).
  const std::string& failsafe_reason() const { return failsafe_reason_; }

  static uint64_t to_us(int64_t t_ns) { return static_cast<uint64_t>(t_ns / 1000); }

 private:
  StackConfig config_;
  planner::RacePlanner planner_;
  controller::ImageBasedController control_;
  controller::OffboardLink link_;
  controller::Setpoint setpoint_;
  std::string failsafe_reason_;
};

}  // namespace evrace::race
