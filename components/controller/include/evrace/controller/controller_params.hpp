#pragma once
// The controller's parameters (node name "controller"), from params/controller.yaml with core's
// ParamFile. Defaults live in ControlParams (control_law.hpp); the table documents each key.

#include <string>
#include <vector>

#include "evrace/controller/control_law.hpp"
#include "evrace/controller/offboard_link.hpp"

namespace evrace::core {
class ParamFile;
template <typename Config>
class ParamTable;
}  // namespace evrace::core

namespace evrace::controller {

// The controller node: the law, the PX4 offboard link and the node's own timing.
struct ControllerNodeParams {
  ControlParams law;
  OffboardLinkParams offboard;
  double rate_hz = 50.0;           // control ticks: heartbeat, setpoint, commands (PX4: > 2 Hz)
  bool land_when_finished = true;  // land once the planner reports every lap flown
};

// Every controller key with unit, range and description: what the loader checks, and the source
// of params/controller.yaml and the README's table (`evrace params controller`). The law's keys
// are top level, the offboard link's under offboard.*.
const core::ParamTable<ControllerNodeParams>& controller_param_table();

// Reads every key, checks ranges, calls finish(), then validate() (cross-key rules). Throws
// core::ParamError naming the source, the key and the value.
ControllerNodeParams load_controller_node_params(core::ParamFile& file);
ControllerNodeParams load_controller_node_params(const std::string& path,
                                                 const std::vector<std::string>& overrides);
// The law's part only (the lockstep race flies its own link).
ControlParams load_controller_params(const std::string& path, const std::vector<std::string>& overrides);

}  // namespace evrace::controller
