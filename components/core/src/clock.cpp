#include "evrace/core/clock.hpp"

#include <chrono>

namespace evrace::core {

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

std::int64_t monotonic_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

RosTime to_ros_time(std::int64_t ns) {
  std::int64_t sec = ns / 1'000'000'000;
  std::int64_t rem = ns % 1'000'000'000;
  if (rem < 0) {  // floor, so that nanosec stays non-negative
    rem += 1'000'000'000;
    sec -= 1;
  }
  return RosTime{static_cast<std::int32_t>(sec), static_cast<std::uint32_t>(rem)};
}

std::int64_t from_ros_time(RosTime t) {
  return static_cast<std::int64_t>(t.sec) * 1'000'000'000 + static_cast<std::int64_t>(t.nanosec);
}

}  // namespace evrace::core
