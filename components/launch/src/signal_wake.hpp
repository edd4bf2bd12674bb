#pragma once
// Signal handlers that wake the supervisor's poll() through its self-pipe (private to evrace_launch).

#include <signal.h>

namespace evrace::launch {

inline constexpr char kWakeChild = 'C';     // SIGCHLD: some child changed state, reap
inline constexpr char kWakeShutdown = 'S';  // SIGINT/SIGTERM or request_shutdown(): stop or escalate

// While alive, SIGCHLD (and SIGINT/SIGTERM with handle_stop_signals) write one byte to wake_fd;
// the previous handlers come back on destruction. One at a time per process.
class SignalWake {
 public:
  SignalWake(int wake_fd, bool handle_stop_signals);
  ~SignalWake();
  SignalWake(const SignalWake&) = delete;
  SignalWake& operator=(const SignalWake&) = delete;

 private:
  bool stop_signals_;
  struct sigaction old_chld_ {};
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

}  // namespace evrace::launch
