#include "evrace/race/race_stack.hpp"

namespace evrace::race {

RaceStack::RaceStack(const StackConfig& config)
    : config_(config), planner_(config.planner), control_(config.control), link_(config.link) {
  if (!config_.gate_map.gates.empty()) planner_.set_map(config_.gate_map);
}

planner::TargetDecision RaceStack::on_detections(int64_t t_ns, int64_t window_ns,
                                                 std::span<const planner::GateBox> boxes) {
  const planner::TargetDecision d = planner_.on_window(window_ns, boxes);
  control_.on_detections(t_ns);
  if (d.state == planner::TargetState::Passed) control_.on_gate_passed(t_ns);
  if (d.target) control_.on_target(t_ns, d.target->cx, d.target->cy);
  if (d.next_gate_bearing) control_.on_search_bearing(t_ns, *d.next_gate_bearing);
  if (d.next_gate_distance) control_.on_gate_distance(t_ns, *d.next_gate_distance);
  if (d.finished && config_.land_after_finish && link_.phase() == controller::FlightPhase::Racing) {
    link_.land(to_us(t_ns));
  }
  return d;
}

controller::OffboardOutputs RaceStack::tick(int64_t t_ns, const core::px4::VehicleOdometry& odometry,
                                            const core::px4::VehicleStatus& status) {
  const uint64_t now_us = to_us(t_ns);
  link_.on_odometry(odometry, now_us);
  link_.on_status(status);
  if (planner_.has_map() && odometry.timestamp_us != 0) {  // 0: PX4 has not reported yet
    planner_.on_pose({odometry.position[0], odometry.position[1], odometry.position[2],
                      controller::yaw_from_quaternion(odometry.q)});
  }
  if (link_.phase() == controller::FlightPhase::Racing) {
    setpoint_ = control_.update(t_ns);
    if (setpoint_.mode == controller::Mode::Land) {
      if (failsafe_reason_.empty()) failsafe_reason_ = "the controller's failsafe landed (no target)";
      link_.land(now_us);
    }
  }
  return link_.tick(now_us, setpoint_);
}

}  // namespace evrace::race
