#pragma once
// The options every live participant command takes, as `ros2 run` nodes do: namespace, remapping
// rules and the Fast DDS XML profiles.

#include <CLI/CLI.hpp>

#include <filesystem>
#include <string>
#include <vector>

#include "evrace/core/participant.hpp"

namespace evrace::tools {

struct NodeCli {
  std::string ns = "/";
  std::vector<std::string> remaps;
  std::string qos_file;
};

inline void add_node_cli(CLI::App& cmd, NodeCli& o) {
  cmd.add_option("--ns", o.ns, "ROS namespace of the node");
  cmd.add_option("--remap", o.remaps, "ROS remapping from:=to (repeatable)");
  cmd.add_option("--qos-file", o.qos_file, "Fast DDS XML profiles (default params/qos/evrace_qos.xml)");
}

// The params file a command reads: the one given, else params/<file_stem>.yaml when it exists
// (the repository's shipped defaults, run from the checkout), else none (built-in defaults).
inline std::string params_file_or_default(const std::string& given, const std::string& file_stem) {
  if (!given.empty()) return given;
  const std::string shipped = "params/" + file_stem + ".yaml";
  return std::filesystem::exists(shipped) ? shipped : std::string();
}

inline core::ParticipantOptions participant_options(core::ParticipantOptions p, const NodeCli& o) {
  p.ns = o.ns;
  p.remaps = o.remaps;
  p.profiles_file = o.qos_file;
  return p;
}

}  // namespace evrace::tools
