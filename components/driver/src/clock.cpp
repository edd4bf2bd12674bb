#include "evrace/driver/clock.hpp"

#include <chrono>
#include <thread>

namespace evrace::driver {

int64_t SystemClock::now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

void SystemClock::sleep_until_ns(int64_t t_ns) {
  const std::chrono::system_clock::time_point target{
      std::chrono::duration_cast<std::chrono::system_clock::duration>(std::chrono::nanoseconds(t_ns))};
  std::this_thread::sleep_until(target);
}

}  // namespace evrace::driver
