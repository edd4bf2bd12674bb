#pragma once
// A process as the supervisor tracks it, and its output printed as "[name-PID] line"
// (private to evrace_launch).

#include <chrono>
#include <iosfwd>
#include <string>
#include <vector>

#include "child_process.hpp"

namespace evrace::launch {

enum class ProcessState { kPending, kRunning, kExited, kNotStarted };

struct ManagedProcess {
  const ProcessSpec* spec = nullptr;
  size_t index = 0;  // picks its colour
  std::chrono::steady_clock::time_point start_at;
  ProcessState state = ProcessState::kPending;
  ChildProcess child;
  LineSplitter out_lines, err_lines;
  bool interrupted = false;  // the launcher sent it SIGINT: dying by SIGINT is then clean
  std::string failure;       // empty: clean, or never started because the launch stopped first
};

class OutputPrinter {
 public:
  OutputPrinter(std::ostream& out, std::ostream& err, bool color) : out_(out), err_(err), color_(color) {}

  // One read of a readable pipe (so a chatty process cannot starve the others); EOF closes it.
  void read_chunk(ManagedProcess& m, bool is_err);
  // After the process has exited: what is left in its pipes, then the partial last lines.
  void drain(ManagedProcess& m);

 private:
  std::string prefix(const ManagedProcess& m) const;
  void print(const ManagedProcess& m, bool is_err, const std::vector<std::string>& lines);

  std::ostream& out_;
  std::ostream& err_;
  bool color_;
};

// "exit code 3", or ros2 launch's negative code for a signal: "exit code -15 (SIGTERM)".
std::string exit_text(int status);

}  // namespace evrace::launch
