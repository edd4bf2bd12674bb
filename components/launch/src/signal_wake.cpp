#include "signal_wake.hpp"

#include <unistd.h>

#include <atomic>
#include <cerrno>

namespace evrace::launch {

namespace {

std::atomic<int> g_wake_fd{-1};  // lock-free, so the handler may read it

void on_signal(int sig) {
  const int saved_errno = errno;
  const int fd = g_wake_fd.load();
  if (fd >= 0) {
    const char byte = sig == SIGCHLD ? kWakeChild : kWakeShutdown;
    const ssize_t n = write(fd, &byte, 1);  // a full pipe already wakes poll(): ignore EAGAIN
    (void)n;
  }
  errno = saved_errno;
}

}  // namespace

SignalWake::SignalWake(int wake_fd, bool handle_stop_signals) : stop_signals_(handle_stop_signals) {
  g_wake_fd.store(wake_fd);
  struct sigaction action {};
  action.sa_handler = on_signal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART | SA_NOCLDSTOP;
  sigaction(SIGCHLD, &action, &old_chld_);
  if (stop_signals_) {
    sigaction(SIGINT, &action, &old_int_);
    sigaction(SIGTERM, &action, &old_term_);
  }
}

SignalWake::~SignalWake() {
  sigaction(SIGCHLD, &old_chld_, nullptr);
  if (stop_signals_) {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  g_wake_fd.store(-1);
}

}  // namespace evrace::launch
