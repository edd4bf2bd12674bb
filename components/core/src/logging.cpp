#include "evrace/core/logging.hpp"

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "evrace/core/clock.hpp"

namespace evrace::core {

namespace {

const long long process_start_ns = monotonic_ns();

LogLevel level_from_env() {
  const char* env = std::getenv("EVRACE_LOG_LEVEL");
  if (env == nullptr || *env == '\0') return LogLevel::info;
  try {
    return parse_log_level(env);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "evrace: %s; using info\n", e.what());
    return LogLevel::info;
  }
}

std::atomic<int>& level_slot() {
  static std::atomic<int> level{static_cast<int>(level_from_env())};
  return level;
}

const char* level_name(LogLevel level) {
  switch (level) {
    case LogLevel::debug:
      return "DEBUG";
    case LogLevel::info:
      return "INFO";
    case LogLevel::warn:
      return "WARN";
    case LogLevel::error:
      return "ERROR";
    case LogLevel::off:
      break;
  }
  return "OFF";
}

}  // namespace

LogLevel parse_log_level(std::string_view text) {
  if (text == "debug" || text == "DEBUG") return LogLevel::debug;
  if (text == "info" || text == "INFO") return LogLevel::info;
  if (text == "warn" || text == "WARN" || text == "warning") return LogLevel::warn;
  if (text == "error" || text == "ERROR") return LogLevel::error;
  if (text == "off" || text == "OFF") return LogLevel::off;
  throw std::invalid_argument(
      fmt::format("bad log level '{}' (expected debug, info, warn, error or off)", text));
}

LogLevel log_level() { return static_cast<LogLevel>(level_slot().load(std::memory_order_relaxed)); }

void set_log_level(LogLevel level) {
  level_slot().store(static_cast<int>(level), std::memory_order_relaxed);
}

std::string format_log_line(LogLevel level, std::string_view name, long long monotonic_ns,
                            std::string_view message) {
  const long long us = monotonic_ns / 1000;
  return fmt::format("[{:5d}.{:06d}] [{}] [{}]: {}\n", us / 1'000'000, us % 1'000'000,
                     level_name(level), name, message);
}

void Logger::write(LogLevel level, std::string_view message) const {
  const std::string line =
      format_log_line(level, name_, monotonic_ns() - process_start_ns, message);
  std::fwrite(line.data(), 1, line.size(), stderr);  // one write keeps lines whole across threads
}

}  // namespace evrace::core
