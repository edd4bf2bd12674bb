#pragma once
// SimConfig from params/sim.yaml (node "sim", ROS 2 params-file layout, evrace_core ParamFile).
// Every key of SimConfig is read with its range; unknown keys are errors. Target evrace_sim_params.

#include <string>
#include <vector>

#include "evrace/core/param_table.hpp"
#include "evrace/core/params.hpp"
#include "evrace/sim/simulator.hpp"

namespace evrace::sim {

// Every sim key with unit, range and description: what the loader checks, and the source of
// params/sim.yaml and the README's table (`evrace params sim`).
const core::ParamTable<SimConfig>& sim_param_table();

// Reads every present key into `config` (absent keys keep the struct defaults). Throws
// core::ParamError naming the source, key and bad value.
void read_sim_params(core::ParamFile& file, SimConfig& config);

// load(path, "sim") + overrides ("key:=value") + read_sim_params + finish() + cross-checks.
SimConfig load_sim_config(const std::string& path, const std::vector<std::string>& overrides = {});

}  // namespace evrace::sim
