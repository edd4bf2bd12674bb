#include "evrace/core/shutdown.hpp"

#include <fcntl.h>
#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <stdexcept>
#include <system_error>

namespace evrace::core {

namespace {

volatile std::sig_atomic_t g_stop = 0;
volatile std::sig_atomic_t g_signal = 0;
int g_pipe[2] = {-1, -1};
std::atomic<bool> g_installed{false};
struct sigaction g_old_int {};
struct sigaction g_old_term {};

void wake_waiters() {
  const char byte = 1;
  // The pipe is never drained while stopped, so a full pipe (EAGAIN) still wakes everyone.
  [[maybe_unused]] const ssize_t n = ::write(g_pipe[1], &byte, 1);
}

extern "C" void on_signal(int sig) {
  if (g_stop != 0) ::_exit(128 + sig);  // second Ctrl-C: the user insists
  g_stop = 1;
  g_signal = sig;
  wake_waiters();
}

}  // namespace

ShutdownSignal::ShutdownSignal() {
  if (g_installed.exchange(true)) {
    throw std::logic_error("only one ShutdownSignal may exist at a time");
  }
  if (::pipe2(g_pipe, O_CLOEXEC | O_NONBLOCK) != 0) {
    g_installed = false;
    throw std::system_error(errno, std::generic_category(), "ShutdownSignal: pipe2");
  }
  g_stop = 0;
  g_signal = 0;
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  ::sigaction(SIGINT, &sa, &g_old_int);
  ::sigaction(SIGTERM, &sa, &g_old_term);
}

ShutdownSignal::~ShutdownSignal() {
  ::sigaction(SIGINT, &g_old_int, nullptr);
  ::sigaction(SIGTERM, &g_old_term, nullptr);
  ::close(g_pipe[0]);
  ::close(g_pipe[1]);
  g_pipe[0] = g_pipe[1] = -1;
  g_installed = false;
}

bool ShutdownSignal::stop_requested() const { return g_stop != 0; }

int ShutdownSignal::signal_number() const { return g_signal; }

void ShutdownSignal::request_stop() {
  g_stop = 1;
  wake_waiters();
}

bool ShutdownSignal::wait_for(std::chrono::nanoseconds timeout) const {
  using clock = std::chrono::steady_clock;
  // Capped so that a "forever" timeout cannot overflow the deadline.
  const auto deadline =
      clock::now() + std::min<std::chrono::nanoseconds>(timeout, std::chrono::hours(24 * 365));
  while (g_stop == 0) {
    const auto left = deadline - clock::now();
    if (left <= std::chrono::nanoseconds::zero()) return true;
    // Round up so that a sub-millisecond wait still sleeps instead of spinning.
    const auto ms = std::chrono::ceil<std::chrono::milliseconds>(left).count();
    pollfd fd{g_pipe[0], POLLIN, 0};
    const int rc = ::poll(&fd, 1, static_cast<int>(ms));
    if (rc < 0 && errno != EINTR) {
      throw std::system_error(errno, std::generic_category(), "ShutdownSignal: poll");
    }
  }
  return false;
}

}  // namespace evrace::core
