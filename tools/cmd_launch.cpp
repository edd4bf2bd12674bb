// evrace launch FILE [--host drone|ground|all] [--arg NAME=VALUE ...] [--dry-run]: runs the
// processes of a bringup file (bringup/*.yaml) like `ros2 launch`, with their output prefixed
// "[name-PID]", until all have exited, a required one exits or Ctrl-C (components/launch).
#include <fmt/core.h>
#include <unistd.h>

#include <cstdlib>
#include <iostream>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "commands.hpp"
#include "evrace/launch/launch_file.hpp"
#include "evrace/launch/supervisor.hpp"

namespace evrace::tools {

namespace {

struct LaunchCommand {
  std::string file;
  std::string host = "all";
  std::vector<std::string> args;
  bool dry_run = false;
  double sigterm_timeout_s = 5.0;
  bool no_color = false;
};

void run_launch(const LaunchCommand& c) {
  launch::LoadOptions load;
  for (const std::string& text : c.args) {
    const auto [name, value] = launch::parse_arg_override(text);
    load.overrides[name] = value;  // the last one given wins
  }
  const launch::LaunchDescription desc = launch::load_launch_file(c.file, load);
  const std::vector<launch::ProcessSpec> selected = launch::select_host(desc, launch::parse_host_selection(c.host));
  if (selected.empty()) {
    throw std::runtime_error(fmt::format("{}: no process runs on host '{}'", c.file, c.host));
  }
  if (c.dry_run) {
    fmt::print("{}: {}{} of {} processes for host {}\n", c.file,
               desc.description.empty() ? "" : desc.description + "; ", selected.size(), desc.processes.size(),
               c.host);
    fmt::print("{}", launch::describe(selected));
    return;
  }
  launch::SupervisorOptions options;
  options.sigterm_timeout_s = c.sigterm_timeout_s;
  options.color = !c.no_color && std::getenv("NO_COLOR") == nullptr && isatty(STDOUT_FILENO) && isatty(STDERR_FILENO);
  options.handle_signals = true;  // Ctrl-C stops the children (they are in their own groups)
  launch::Supervisor supervisor;
  if (supervisor.run(selected, options, std::cout, std::cerr) != 0) {
    throw std::runtime_error(fmt::format("launch {}: not every process finished cleanly (summary above)", c.file));
  }
}

}  // namespace

void register_launch(CLI::App& app) {
  auto c = std::make_shared<LaunchCommand>();
  CLI::App* cmd = app.add_subcommand(
      "launch", "Run the processes of a bringup file (bringup/*.yaml) like ros2 launch, until they exit or Ctrl-C");
  cmd->add_option("file", c->file, "bringup file, e.g. bringup/NAME.yaml")->required();
  cmd->add_option("--host", c->host, "which entries run: drone (drone + any), ground (ground + any) or all")
      ->check(CLI::IsMember({"drone", "ground", "all"}))
      ->capture_default_str();
  cmd->add_option("--arg", c->args, "NAME=VALUE: override one of the file's launch.args (repeatable)")
      ->allow_extra_args(false);
  cmd->add_flag("--dry-run", c->dry_run, "print each process's resolved command line, env and host; start nothing");
  cmd->add_option("--sigterm-timeout-s", c->sigterm_timeout_s,
                  "seconds a stop waits after SIGINT before SIGTERM, and after SIGTERM before SIGKILL")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_flag("--no-color", c->no_color, "no ANSI colours in the [name-PID] prefixes");
  cmd->callback([c] { run_launch(*c); });
}

}  // namespace evrace::tools
