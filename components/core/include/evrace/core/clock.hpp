#pragma once
// Clocks: now_ns() is wall time (Unix epoch; ROS "system time", used for header stamps),
// monotonic_ns() never jumps (durations, rates, log timestamps).

#include <cstdint>

namespace evrace::core {

std::int64_t now_ns();
std::int64_t monotonic_ns();

// builtin_interfaces/Time layout without the generated type (see time_msg.hpp for that).
// nanosec is always in [0, 1e9), also for times before the epoch.
struct RosTime {
  std::int32_t sec = 0;
  std::uint32_t nanosec = 0;
};

RosTime to_ros_time(std::int64_t ns);
std::int64_t from_ros_time(RosTime t);

}  // namespace evrace::core
