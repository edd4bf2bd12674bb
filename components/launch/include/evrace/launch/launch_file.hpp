#pragma once
// Bringup files (bringup/*.yaml): what a launch runs, parsed, validated and with its args
// substituted, without starting anything (components/launch/README.md has the format).

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace evrace::launch {

// Where a process belongs; kAny runs on either host.
enum class Host { kAny, kDrone, kGround };

// What `--host` picks: every entry, or one host's entries plus the `any` ones.
enum class HostSelection { kAll, kDrone, kGround };

struct ProcessSpec {
  std::string name;                                       // unique, [a-z0-9_-]+
  Host host = Host::kAny;
  std::vector<std::string> command;                       // args substituted, `evrace` resolved
  bool required = false;                                  // its exit stops the others
  std::vector<std::pair<std::string, std::string>> env;   // extra variables, in file order
  double delay_s = 0.0;                                   // start delay after the launch starts
  std::string cwd;                                        // empty: the launcher's own directory
};

struct LaunchDescription {
  std::string source;                                     // the file it was read from
  std::string description;
  std::vector<std::pair<std::string, std::string>> args;  // effective values (overrides applied)
  std::vector<ProcessSpec> processes;                     // in file order
};

struct LoadOptions {
  std::map<std::string, std::string> overrides;  // `--arg name=value`; each must be declared
  std::string evrace_executable;                 // replaces a first word `evrace`; empty: this executable
};

// Reads, validates and substitutes a bringup file. Throws std::runtime_error naming the file, the
// key path (e.g. launch.processes[2].host) and the bad value.
LaunchDescription load_launch_file(const std::string& path, const LoadOptions& options = {});

// "name=value" (from `--arg`) -> {name, value}; throws std::runtime_error without a '=' or a name.
std::pair<std::string, std::string> parse_arg_override(const std::string& text);

// The entries that run on `selection`, in file order.
std::vector<ProcessSpec> select_host(const LaunchDescription& desc, HostSelection selection);

HostSelection parse_host_selection(const std::string& text);  // drone | ground | all
const char* host_name(Host host);                              // drone | ground | any

// The path of the running executable (readlink /proc/self/exe).
std::string self_executable();

// A word as a POSIX shell would need it: unchanged when safe, else single-quoted.
std::string shell_quote(const std::string& word);
std::string shell_join(const std::vector<std::string>& words);

// `--dry-run`: one block per process (resolved command line, env, host, options).
std::string describe(const std::vector<ProcessSpec>& processes);

}  // namespace evrace::launch
