#include "process_output.hpp"

#include <fmt/core.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <ostream>

namespace evrace::launch {

namespace {

const char* const kColors[] = {"\033[36m", "\033[35m", "\033[33m", "\033[32m", "\033[34m", "\033[91m"};
constexpr size_t kColorCount = sizeof(kColors) / sizeof(kColors[0]);
constexpr size_t kMaxDrainBytes = 1 << 20;  // after a child exits, a grandchild may keep writing

void close_fd(int& fd) {
  if (fd >= 0) close(fd);
  fd = -1;
}

}  // namespace

std::string OutputPrinter::prefix(const ManagedProcess& m) const {
  const std::string tag = fmt::format("[{}-{}]", m.spec->name, m.child.pid);
  return color_ ? fmt::format("{}{}\033[0m", kColors[m.index % kColorCount], tag) : tag;
}

void OutputPrinter::print(const ManagedProcess& m, bool is_err, const std::vector<std::string>& lines) {
  if (lines.empty()) return;
  std::ostream& os = is_err ? err_ : out_;
  for (const std::string& line : lines) os << prefix(m) << ' ' << line << '\n';
  os << std::flush;
}

void OutputPrinter::read_chunk(ManagedProcess& m, bool is_err) {
  int& fd = is_err ? m.child.err_fd : m.child.out_fd;
  LineSplitter& splitter = is_err ? m.err_lines : m.out_lines;
  char buffer[4096];
  const ssize_t n = read(fd, buffer, sizeof(buffer));
  if (n < 0 && (errno == EAGAIN || errno == EINTR)) return;
  std::vector<std::string> lines;
  if (n > 0) {
    splitter.feed(buffer, static_cast<size_t>(n), lines);
  } else {
    std::string partial;
    if (splitter.take_partial(partial)) lines.push_back(partial);
    close_fd(fd);
  }
  print(m, is_err, lines);
}

void OutputPrinter::drain(ManagedProcess& m) {
  for (bool is_err : {false, true}) {
    int& fd = is_err ? m.child.err_fd : m.child.out_fd;
    LineSplitter& splitter = is_err ? m.err_lines : m.out_lines;
    size_t total = 0;
    while (fd >= 0 && total < kMaxDrainBytes) {
      char buffer[4096];
      const ssize_t n = read(fd, buffer, sizeof(buffer));
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) break;
      total += static_cast<size_t>(n);
      std::vector<std::string> lines;
      splitter.feed(buffer, static_cast<size_t>(n), lines);
      print(m, is_err, lines);
    }
    std::string partial;
    if (splitter.take_partial(partial)) print(m, is_err, {partial});
    close_fd(fd);
  }
}

std::string exit_text(int status) {
  if (WIFEXITED(status)) return fmt::format("exit code {}", WEXITSTATUS(status));
  if (WIFSIGNALED(status)) {
    const char* name = sigabbrev_np(WTERMSIG(status));
    return fmt::format("exit code -{} (SIG{})", WTERMSIG(status), name != nullptr ? name : "?");
  }
  return fmt::format("wait status {}", status);
}

}  // namespace evrace::launch
