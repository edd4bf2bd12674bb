#include "child_process.hpp"

#include <fcntl.h>
#include <pthread.h>
#include <fmt/core.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <set>
#include <stdexcept>

extern char** environ;

namespace evrace::launch {

namespace {

// What the child reports through its close-on-exec status pipe when it cannot exec.
struct StartFailure {
  int step;  // 0: chdir, 1: exec
  int error;
};

void close_fd(int& fd) {
  if (fd >= 0) close(fd);
  fd = -1;
}

std::vector<std::string> child_environment(const ProcessSpec& spec) {
  std::set<std::string> overridden;
  for (const auto& var : spec.env) overridden.insert(var.first);
  std::vector<std::string> env;
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string entry(*e);
    if (overridden.count(entry.substr(0, entry.find('='))) == 0) env.push_back(entry);
  }
  for (const auto& [name, value] : spec.env) env.push_back(name + "=" + value);
  return env;
}

// In the forked child: only async-signal-safe calls until exec.
[[noreturn]] void exec_child(const ProcessSpec& spec, char* const* argv, char* const* envp, int out_w, int err_w,
                             int status_w, pid_t launcher) {
  setpgid(0, 0);  // its own group: the terminal's Ctrl-C reaches only the launcher, which forwards it
  // Stop with the launcher if it dies without stopping us (e.g. SIGKILL).
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (getppid() != launcher) _exit(127);
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  for (int sig : {SIGINT, SIGTERM, SIGCHLD, SIGPIPE, SIGHUP, SIGQUIT}) sigaction(sig, &dfl, nullptr);
  sigset_t none;
  sigemptyset(&none);
  sigprocmask(SIG_SETMASK, &none, nullptr);  // the launcher blocked everything around fork()
  const int null_fd = open("/dev/null", O_RDONLY);
  if (null_fd >= 0) dup2(null_fd, STDIN_FILENO);
  dup2(out_w, STDOUT_FILENO);
  dup2(err_w, STDERR_FILENO);
  StartFailure failure{0, 0};
  if (!spec.cwd.empty() && chdir(spec.cwd.c_str()) != 0) {
    failure = {0, errno};
  } else {
    execvpe(argv[0], argv, envp);
    failure = {1, errno};
  }
  const ssize_t n = write(status_w, &failure, sizeof(failure));
  (void)n;
  _exit(127);
}

}  // namespace

ChildProcess spawn(const ProcessSpec& spec) {
  // Everything the child needs is built before fork: after it only async-signal-safe calls.
  std::vector<std::string> command = spec.command;
  std::vector<char*> argv;
  for (std::string& word : command) argv.push_back(word.data());
  argv.push_back(nullptr);
  std::vector<std::string> env = child_environment(spec);
  std::vector<char*> envp;
  for (std::string& entry : env) envp.push_back(entry.data());
  envp.push_back(nullptr);

  int out_pipe[2] = {-1, -1}, err_pipe[2] = {-1, -1}, status_pipe[2] = {-1, -1};
  if (pipe2(out_pipe, O_CLOEXEC) != 0 || pipe2(err_pipe, O_CLOEXEC) != 0 || pipe2(status_pipe, O_CLOEXEC) != 0) {
    const int error = errno;
    for (int fd : {out_pipe[0], out_pipe[1], err_pipe[0], err_pipe[1]}) {
      if (fd >= 0) close(fd);
    }
    throw std::runtime_error(fmt::format("pipe: {}", std::strerror(error)));
  }
  // Signals wait until the child has reset its handlers: a Ctrl-C in between must not run the
  // launcher's handler in the child (it would write to the launcher's wake pipe).
  sigset_t all, previous;
  sigfillset(&all);
  pthread_sigmask(SIG_BLOCK, &all, &previous);
  const pid_t launcher = getpid();
  const pid_t pid = fork();
  if (pid == 0) exec_child(spec, argv.data(), envp.data(), out_pipe[1], err_pipe[1], status_pipe[1], launcher);
  const int fork_error = errno;
  pthread_sigmask(SIG_SETMASK, &previous, nullptr);
  for (int fd : {out_pipe[1], err_pipe[1], status_pipe[1]}) close(fd);
  ChildProcess child{pid, out_pipe[0], err_pipe[0]};
  if (pid < 0) {
    close_fd(child.out_fd);
    close_fd(child.err_fd);
    close(status_pipe[0]);
    throw std::runtime_error(fmt::format("fork: {}", std::strerror(fork_error)));
  }
  setpgid(pid, pid);  // also here, so the group exists before we might signal it

  StartFailure failure{};
  ssize_t n = 0;
  do {
    n = read(status_pipe[0], &failure, sizeof(failure));  // EOF: exec succeeded
  } while (n < 0 && errno == EINTR);
  close(status_pipe[0]);
  if (n == static_cast<ssize_t>(sizeof(failure))) {
    int status = 0;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    close_fd(child.out_fd);
    close_fd(child.err_fd);
    if (failure.step == 0) {
      throw std::runtime_error(
          fmt::format("cannot change directory to '{}': {}", spec.cwd, std::strerror(failure.error)));
    }
    throw std::runtime_error(fmt::format("cannot run '{}': {}", spec.command[0], std::strerror(failure.error)));
  }
  for (int fd : {child.out_fd, child.err_fd}) fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) | O_NONBLOCK);
  return child;
}

void LineSplitter::feed(const char* data, size_t size, std::vector<std::string>& lines) {
  for (size_t i = 0; i < size; ++i) {
    if (data[i] == '\n') {
      lines.push_back(std::move(pending_));
      pending_.clear();
    } else {
      pending_ += data[i];
      if (pending_.size() >= kMaxLine) {
        lines.push_back(std::move(pending_));
        pending_.clear();
      }
    }
  }
}

bool LineSplitter::take_partial(std::string& line) {
  if (pending_.empty()) return false;
  line = std::move(pending_);
  pending_.clear();
  return true;
}

}  // namespace evrace::launch
