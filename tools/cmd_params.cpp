// evrace params NODE [--markdown]: the parameter file of a node (or its README table), generated
// from the component's parameter table. The shipped files are this output:
//   evrace params detector > params/detector.yaml
#include <fmt/core.h>

#include <functional>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>

#include "commands.hpp"
#include "evrace/controller/controller_params.hpp"
#include "evrace/core/param_table.hpp"
#include "evrace/detector/detector_config.hpp"
#include "evrace/driver/driver_params.hpp"
#include "evrace/flightsim/flightsim_params.hpp"
#include "evrace/planner/planner_params.hpp"
#include "evrace/recorder/bag_source.hpp"
#include "evrace/recorder/player.hpp"
#include "evrace/recorder/recorder_params.hpp"
#include "evrace/sim/sim_params.hpp"
#include "evrace/sim/sim_source.hpp"

namespace evrace::tools {

namespace {

struct Generators {
  std::function<std::string()> yaml;
  std::function<std::string()> markdown;
};

template <typename Config>
Generators generators(const core::ParamTable<Config>& table) {
  return {[&table] { return table.yaml(); }, [&table] { return table.markdown(); }};
}

const std::map<std::string, Generators>& nodes() {
  static const std::map<std::string, Generators> all = {
      {"controller", generators(controller::controller_param_table())},
      {"detector", generators(detector::detector_param_table())},
      {"planner", generators(planner::planner_param_table())},
      {"flightsim", generators(flightsim::flightsim_param_table())},
      // The driver's own table plus the sections of the sources registered (register_sources).
      {"driver", {[] { return driver::driver_params_yaml(); },
                  [] { return driver::driver_params_markdown(); }}},
      {"recorder", generators(recorder::recorder_param_table())},
      {"player", generators(recorder::player_param_table())},
      {"sim", generators(sim::sim_param_table())},
  };
  return all;
}

// The sources `evrace drive` registers: their params sections belong in the driver's file.
void register_sources() {
  recorder::register_bag_source();
  sim::register_sim_source();
}

}  // namespace

void register_params(CLI::App& app) {
  auto node = std::make_shared<std::string>();
  auto markdown = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand(
      "params", "Print a node's parameter file (params/NODE.yaml) generated from its table");
  std::string names;
  for (const auto& [name, gen] : nodes()) names += (names.empty() ? "" : ", ") + name;
  cmd->add_option("node", *node, "one of: " + names)->required();
  cmd->add_flag("--markdown", *markdown, "the README's Markdown table instead of the YAML file");
  cmd->callback([node, markdown] {
    const auto it = nodes().find(*node);
    if (it == nodes().end())
      throw std::runtime_error(fmt::format("no parameter table for node '{}'", *node));
    register_sources();
    fmt::print("{}", *markdown ? it->second.markdown() : it->second.yaml());
  });
}

}  // namespace evrace::tools
