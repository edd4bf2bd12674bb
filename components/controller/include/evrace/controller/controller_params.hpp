#pragma once
// The controller's parameters (node name "controller"), from params/controller.yaml with core's
// ParamFile. Defaults live in ControlParams (control_law.hpp); the table documents each key.

#include <string>
#include <vector>

#include "evrace/controller/control_law.hpp"

namespace evrace::core {
class ParamFile;
template <typename Config>
class ParamTable;
}  // namespace evrace::core

namespace evrace::controller {

// Every controller key with unit, range and description: what the loader checks, and the source
// of params/controller.yaml and the README's table (`evrace params controller`).
const core::ParamTable<ControlParams>& controller_param_table();

// Reads every key, checks ranges, calls finish(), then validate() (cross-key rules). Throws
// core::ParamError naming the source, the key and the value.
ControlParams load_controller_params(core::ParamFile& file);
ControlParams load_controller_params(const std::string& path, const std::vector<std::string>& overrides);

}  // namespace evrace::controller
