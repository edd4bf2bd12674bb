#pragma once
// Conversions between nanoseconds and the generated builtin_interfaces::msg::Time.

#include <cstdint>

#include "builtin_interfaces/msg/Time.h"
#include "evrace/core/clock.hpp"

namespace evrace::core {

inline builtin_interfaces::msg::Time to_time_msg(std::int64_t ns) {
  const RosTime t = to_ros_time(ns);
  builtin_interfaces::msg::Time msg;
  msg.sec(t.sec);
  msg.nanosec(t.nanosec);
  return msg;
}

inline std::int64_t from_time_msg(const builtin_interfaces::msg::Time& msg) {
  return from_ros_time(RosTime{msg.sec(), msg.nanosec()});
}

}  // namespace evrace::core
