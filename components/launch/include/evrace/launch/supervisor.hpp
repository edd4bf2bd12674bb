#pragma once
// Supervisor: starts the processes of a launch, prefixes their output lines, stops them all on
// Ctrl-C or when a required one exits, and reports how each ended (like `ros2 launch`).

#include <iosfwd>
#include <vector>

#include "evrace/launch/launch_file.hpp"

namespace evrace::launch {

struct SupervisorOptions {
  double sigterm_timeout_s = 5.0;  // SIGINT -> wait this long -> SIGTERM -> wait -> SIGKILL
  bool color = false;              // ANSI colour per process (for a terminal)
  // Handle SIGINT/SIGTERM sent to this process as request_shutdown() while run() is active
  // (the command line); tests leave it off and call request_shutdown().
  bool handle_signals = false;
};

class Supervisor {
 public:
  Supervisor();
  ~Supervisor();
  Supervisor(const Supervisor&) = delete;
  Supervisor& operator=(const Supervisor&) = delete;

  // Runs the processes until all have exited; 0 when every one ended cleanly (exit status 0, or
  // SIGINT after the launcher asked them to stop), else 1 with the failed ones named on `err`.
  // Child stdout lines go to `out`, stderr lines to `err`, as "[name-PID] line". SIGCHLD is
  // handled while it runs, so only one Supervisor may run at a time in a process.
  int run(const std::vector<ProcessSpec>& processes, const SupervisorOptions& options,
          std::ostream& out, std::ostream& err);

  // Stops the launch (SIGINT to every process group); a second call escalates at once.
  // Async-signal-safe and callable from any thread; a request before run() stops it at start.
  void request_shutdown();

 private:
  int wake_read_fd_ = -1;   // self-pipe: SIGCHLD, signals and request_shutdown() wake poll()
  int wake_write_fd_ = -1;
};

}  // namespace evrace::launch
