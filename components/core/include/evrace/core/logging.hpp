#pragma once
// A tiny fmt logger: one line per call on stderr,
//   [  12.345678] [INFO] [driver]: published 1000 packets
// with seconds on the monotonic clock since the process started. The level comes from
// EVRACE_LOG_LEVEL (debug|info|warn|error|off; read once) or set_log_level().

#include <fmt/core.h>

#include <string>
#include <string_view>
#include <utility>

namespace evrace::core {

enum class LogLevel { debug = 0, info = 1, warn = 2, error = 3, off = 4 };

// Throws std::invalid_argument naming the bad text.
LogLevel parse_log_level(std::string_view text);
LogLevel log_level();
void set_log_level(LogLevel level);

// The line (with its newline) that a log call writes; separate so it can be tested.
std::string format_log_line(LogLevel level, std::string_view name, long long monotonic_ns,
                            std::string_view message);

class Logger {
 public:
  explicit Logger(std::string name) : name_(std::move(name)) {}

  template <typename... Args>
  void debug(fmt::format_string<Args...> f, Args&&... args) const {
    log(LogLevel::debug, f, std::forward<Args>(args)...);
  }
  template <typename... Args>
  void info(fmt::format_string<Args...> f, Args&&... args) const {
    log(LogLevel::info, f, std::forward<Args>(args)...);
  }
  template <typename... Args>
  void warn(fmt::format_string<Args...> f, Args&&... args) const {
    log(LogLevel::warn, f, std::forward<Args>(args)...);
  }
  template <typename... Args>
  void error(fmt::format_string<Args...> f, Args&&... args) const {
    log(LogLevel::error, f, std::forward<Args>(args)...);
  }

  bool enabled(LogLevel level) const { return level >= log_level() && level != LogLevel::off; }
  const std::string& name() const { return name_; }
  void write(LogLevel level, std::string_view message) const;

 private:
  template <typename... Args>
  void log(LogLevel level, fmt::format_string<Args...> f, Args&&... args) const {
    if (enabled(level)) write(level, fmt::format(f, std::forward<Args>(args)...));
  }

  std::string name_;
};

}  // namespace evrace::core
