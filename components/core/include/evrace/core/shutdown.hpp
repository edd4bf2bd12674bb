#pragma once
// Clean shutdown on SIGINT/SIGTERM. The handler only sets a flag and writes one byte to a
// self-pipe (both async-signal-safe); waiters poll the pipe, so every waiting thread wakes up.
// A second signal while stopping exits at once with 128 + signal number.
//
//   ShutdownSignal stop;                         // one instance per process at a time
//   while (stop.wait_for(std::chrono::seconds(1))) publish_diagnostics();

#include <chrono>

namespace evrace::core {

class ShutdownSignal {
 public:
  // Installs the handlers (the previous ones come back in the destructor). Throws
  // std::logic_error if another ShutdownSignal is alive, std::system_error if the pipe fails.
  ShutdownSignal();
  ~ShutdownSignal();
  ShutdownSignal(const ShutdownSignal&) = delete;
  ShutdownSignal& operator=(const ShutdownSignal&) = delete;

  bool stop_requested() const;
  // Sleeps up to `timeout`; returns false as soon as a stop is requested (true: keep running).
  bool wait_for(std::chrono::nanoseconds timeout) const;
  // The same stop from code (e.g. end of a file without looping).
  void request_stop();
  // The signal that requested the stop, 0 if none (or request_stop()).
  int signal_number() const;
};

}  // namespace evrace::core
