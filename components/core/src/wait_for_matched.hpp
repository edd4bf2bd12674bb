#pragma once
// Private to publisher.cpp and subscriber.cpp: the polling loop behind both endpoints'
// wait_for_matched(). Fast DDS has no blocking "wait for match" call, so poll every 5 ms.

#include <chrono>
#include <thread>

namespace evrace::core::detail {

// True once current_matched() reaches count; false when timeout passes first.
template <typename CurrentMatched>
bool wait_for_matched_count(const CurrentMatched& current_matched, int count,
                            std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (current_matched() < count) {
    if (std::chrono::steady_clock::now() >= deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

}  // namespace evrace::core::detail
