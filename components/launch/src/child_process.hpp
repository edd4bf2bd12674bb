#pragma once
// Starting one process of a launch and splitting its output into lines (private to evrace_launch).

#include <sys/types.h>

#include <string>
#include <vector>

#include "evrace/launch/launch_file.hpp"

namespace evrace::launch {

struct ChildProcess {
  pid_t pid = -1;   // also its process group id
  int out_fd = -1;  // read ends of its stdout and stderr pipes, non-blocking
  int err_fd = -1;
};

// Forks and execs spec.command (PATH lookup) in its own process group, with spec.env added to this
// process's environment, stdin from /dev/null and stdout/stderr into pipes. Throws
// std::runtime_error when it cannot start (a failed chdir or exec is reported back by the child).
ChildProcess spawn(const ProcessSpec& spec);

// Splits a byte stream into lines; a line longer than kMaxLine is cut (a child that never writes
// a newline cannot grow the launcher's memory).
class LineSplitter {
 public:
  static constexpr size_t kMaxLine = 64 * 1024;
  void feed(const char* data, size_t size, std::vector<std::string>& lines);
  bool take_partial(std::string& line);  // the rest without a newline, if any

 private:
  std::string pending_;
};

}  // namespace evrace::launch
