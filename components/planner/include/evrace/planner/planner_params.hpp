#pragma once
// The planner node's parameters (node name "planner"), from params/planner.yaml with core's
// ParamFile. The algorithm's defaults live in PlannerParams (race_planner.hpp); the table
// documents each key (`evrace params planner`).

#include <string>
#include <vector>

#include "evrace/planner/race_planner.hpp"

namespace evrace::core {
class ParamFile;
template <typename Config>
class ParamTable;
}  // namespace evrace::core

namespace evrace::planner {

struct PlannerNodeParams {
  PlannerParams planner;
  double status_rate_hz = 5.0;  // RaceStatus at this rate besides every change
  std::string gate_map;         // a gate map file (gate_map.hpp); "" = the paper's reactive planner
  PlannerNodeParams() { planner.hold_s = 1.2; }  // 1.2 m from losing sight to the gate at 1 m/s
};

const core::ParamTable<PlannerNodeParams>& planner_param_table();

// Reads every key, checks ranges, calls finish(), then validate(). Throws core::ParamError
// naming the source, the key and the value.
PlannerNodeParams load_planner_params(core::ParamFile& file);
PlannerNodeParams load_planner_params(const std::string& path, const std::vector<std::string>& overrides);

}  // namespace evrace::planner
