#include "evrace/launch/supervisor.hpp"

#include <fcntl.h>
#include <fmt/core.h>
#include <poll.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <climits>
#include <ostream>
#include <stdexcept>

#include "process_output.hpp"
#include "signal_wake.hpp"

namespace evrace::launch {

namespace {

using Clock = std::chrono::steady_clock;

enum class Stage { kRunning, kInterrupt, kTerminate, kKill };  // how far a stop has gone

Clock::duration seconds(double s) {
  const double capped = s < 1e9 ? s : 1e9;  // about 30 years: keeps the cast from overflowing
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(capped));
}

// The state of one Supervisor::run() call.
class Run {
 public:
  Run(const std::vector<ProcessSpec>& processes, const SupervisorOptions& options, std::ostream& out,
      std::ostream& err, int wake_fd)
      : options_(options), out_(out), err_(err), wake_fd_(wake_fd), printer_(out, err, options.color) {
    const Clock::time_point t0 = Clock::now();
    procs_.resize(processes.size());
    for (size_t i = 0; i < processes.size(); ++i) {
      procs_[i].spec = &processes[i];
      procs_[i].index = i;
      procs_[i].start_at = t0 + seconds(processes[i].delay_s);
    }
  }

  int execute() {
    while (!finished()) {
      const Clock::time_point now = Clock::now();
      if ((stage_ == Stage::kInterrupt || stage_ == Stage::kTerminate) && now >= stage_deadline_) {
        escalate(fmt::format("still running {} s after {}", options_.sigterm_timeout_s,
                             stage_ == Stage::kInterrupt ? "SIGINT" : "SIGTERM"));
      }
      start_due(now);
      if (finished()) break;
      wait_for_events(Clock::now());
      reap();
    }
    return summary();
  }

 private:
  void info(const std::string& text) { out_ << "[INFO] [launch]: " << text << '\n' << std::flush; }
  void warning(const std::string& text) { err_ << "[WARNING] [launch]: " << text << '\n' << std::flush; }
  void error(const std::string& text) { err_ << "[ERROR] [launch]: " << text << '\n' << std::flush; }

  bool finished() const {
    for (const ManagedProcess& m : procs_) {
      if (m.state == ProcessState::kPending || m.state == ProcessState::kRunning) return false;
    }
    return true;
  }

  void start_due(Clock::time_point now) {
    for (ManagedProcess& m : procs_) {
      if (stage_ == Stage::kRunning && m.state == ProcessState::kPending && m.start_at <= now) start(m);
    }
  }

  void start(ManagedProcess& m) {
    try {
      m.child = spawn(*m.spec);
    } catch (const std::exception& e) {
      m.state = ProcessState::kExited;
      m.failure = fmt::format("could not start: {}", e.what());
      error(fmt::format("process '{}' could not start: {}", m.spec->name, e.what()));
      stop_if_required(m);
      return;
    }
    m.state = ProcessState::kRunning;
    info(fmt::format("process started with pid [{}]: {}", m.child.pid, m.spec->name));
  }

  void stop_if_required(const ManagedProcess& m) {
    if (!m.spec->required || stage_ != Stage::kRunning) return;
    info(fmt::format("required process '{}' has exited: stopping the others", m.spec->name));
    begin_stop();
  }

  // Sleeps in poll() until output, a child's exit, a shutdown request or the next deadline.
  void wait_for_events(Clock::time_point now) {
    std::vector<pollfd> fds{{wake_fd_, POLLIN, 0}};
    std::vector<std::pair<ManagedProcess*, bool>> owners;  // per pipe: its process, whether stderr
    for (ManagedProcess& m : procs_) {
      if (m.state != ProcessState::kRunning) continue;
      if (m.child.out_fd >= 0) {
        fds.push_back({m.child.out_fd, POLLIN, 0});
        owners.emplace_back(&m, false);
      }
      if (m.child.err_fd >= 0) {
        fds.push_back({m.child.err_fd, POLLIN, 0});
        owners.emplace_back(&m, true);
      }
    }
    if (poll(fds.data(), fds.size(), timeout_ms(now)) <= 0) return;  // deadline or EINTR: the loop rechecks
    if (fds[0].revents & POLLIN) read_wake_pipe();
    for (size_t k = 1; k < fds.size(); ++k) {
      if (fds[k].revents & (POLLIN | POLLHUP | POLLERR)) {
        printer_.read_chunk(*owners[k - 1].first, owners[k - 1].second);
      }
    }
  }

  int timeout_ms(Clock::time_point now) const {
    bool any = false;
    Clock::time_point next = Clock::time_point::max();
    if (stage_ == Stage::kInterrupt || stage_ == Stage::kTerminate) {
      next = stage_deadline_;
      any = true;
    }
    for (const ManagedProcess& m : procs_) {
      if (stage_ == Stage::kRunning && m.state == ProcessState::kPending && m.start_at < next) {
        next = m.start_at;
        any = true;
      }
    }
    if (!any) return -1;
    if (next <= now) return 0;
    const auto ms = std::chrono::ceil<std::chrono::milliseconds>(next - now).count();
    return ms > INT_MAX ? INT_MAX : static_cast<int>(ms);
  }

  void read_wake_pipe() {
    char bytes[64];
    ssize_t n = 0;
    while ((n = read(wake_fd_, bytes, sizeof(bytes))) > 0) {
      for (ssize_t i = 0; i < n; ++i) {
        if (bytes[i] != kWakeShutdown) continue;  // kWakeChild: reap() follows anyway
        if (stage_ == Stage::kRunning) {
          info("shutdown requested: sending SIGINT to every process");
          begin_stop();
        } else {
          escalate("still running at a second shutdown request");
        }
      }
    }
  }

  void begin_stop() {
    stage_ = Stage::kInterrupt;
    for (ManagedProcess& m : procs_) {
      if (m.state != ProcessState::kPending) continue;
      m.state = ProcessState::kNotStarted;
      info(fmt::format("process not started (the launch is stopping): {}", m.spec->name));
    }
    signal_running(SIGINT);
    stage_deadline_ = Clock::now() + seconds(options_.sigterm_timeout_s);
  }

  void escalate(const std::string& why) {
    if (stage_ != Stage::kInterrupt && stage_ != Stage::kTerminate) return;
    const bool to_kill = stage_ == Stage::kTerminate;
    stage_ = to_kill ? Stage::kKill : Stage::kTerminate;
    for (const ManagedProcess& m : procs_) {
      if (m.state != ProcessState::kRunning) continue;
      warning(fmt::format("process '{}' [pid {}] {}, escalating to {}", m.spec->name, m.child.pid, why,
                          to_kill ? "SIGKILL" : "SIGTERM"));
    }
    signal_running(to_kill ? SIGKILL : SIGTERM);
    stage_deadline_ = Clock::now() + seconds(options_.sigterm_timeout_s);
  }

  // The whole group: a `sh -c` child's own children are stopped too.
  void signal_running(int sig) {
    for (ManagedProcess& m : procs_) {
      if (m.state != ProcessState::kRunning) continue;
      if (sig == SIGINT) m.interrupted = true;
      kill(-m.child.pid, sig);
    }
  }

  void reap() {
    for (ManagedProcess& m : procs_) {
      if (m.state != ProcessState::kRunning) continue;
      int status = 0;
      const pid_t r = waitpid(m.child.pid, &status, WNOHANG);
      if (r == m.child.pid) on_exit(m, status);
    }
  }

  void on_exit(ManagedProcess& m, int status) {
    printer_.drain(m);
    m.state = ProcessState::kExited;
    const bool clean = (WIFEXITED(status) && WEXITSTATUS(status) == 0) ||
                       (m.interrupted && WIFSIGNALED(status) && WTERMSIG(status) == SIGINT);
    if (clean) {
      info(fmt::format("process has finished cleanly [pid {}]", m.child.pid));
    } else {
      m.failure = exit_text(status);
      error(fmt::format("process has died [pid {}, {}, cmd '{}']", m.child.pid, m.failure,
                        shell_join(m.spec->command)));
    }
    stop_if_required(m);
  }

  int summary() {
    std::string failed, not_started;
    size_t failures = 0;
    for (const ManagedProcess& m : procs_) {
      if (m.state == ProcessState::kNotStarted) not_started += (not_started.empty() ? "" : ", ") + m.spec->name;
      if (m.failure.empty()) continue;
      failed += fmt::format("{}{} ({})", failed.empty() ? "" : ", ", m.spec->name, m.failure);
      ++failures;
    }
    if (!not_started.empty()) info(fmt::format("not started: {}", not_started));
    if (failures == 0) {
      info(fmt::format("all {} processes finished cleanly", procs_.size()));
      return 0;
    }
    error(fmt::format("{} of {} processes failed: {}", failures, procs_.size(), failed));
    return 1;
  }

  const SupervisorOptions& options_;
  std::ostream& out_;
  std::ostream& err_;
  int wake_fd_;
  OutputPrinter printer_;
  std::vector<ManagedProcess> procs_;
  Stage stage_ = Stage::kRunning;
  Clock::time_point stage_deadline_;
};

}  // namespace

Supervisor::Supervisor() {
  int fds[2];
  if (pipe2(fds, O_NONBLOCK | O_CLOEXEC) != 0) {
    throw std::runtime_error(fmt::format("launch: cannot create the wake pipe: {}", strerror(errno)));
  }
  wake_read_fd_ = fds[0];
  wake_write_fd_ = fds[1];
}

Supervisor::~Supervisor() {
  close(wake_read_fd_);
  close(wake_write_fd_);
}

int Supervisor::run(const std::vector<ProcessSpec>& processes, const SupervisorOptions& options,
                    std::ostream& out, std::ostream& err) {
  const SignalWake wake(wake_write_fd_, options.handle_signals);
  Run state(processes, options, out, err, wake_read_fd_);
  return state.execute();
}

void Supervisor::request_shutdown() {
  const char byte = kWakeShutdown;
  const ssize_t n = write(wake_write_fd_, &byte, 1);
  (void)n;
}

}  // namespace evrace::launch
