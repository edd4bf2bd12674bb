#pragma once
// The hand-over from the subscription thread to the inference thread, latest wins: a window put
// while the previous one is still waiting replaces it, and the replaced one is counted as
// dropped. Skipping windows breaks the recurrence like lost packets do, so with reset_on_drop
// the window that replaced a dropped one is marked reset_before (the state restarts from zero
// instead of carrying a state that missed part of the stream).
// Lossless mode (bag replays through the live node, playback tests): put() waits until the
// previous window was taken instead of replacing it, so nothing is dropped; the stall reaches
// the publisher through a reliable reader's flow control.

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>
#include <optional>

#include "evrace/detector/window_assembler.hpp"

namespace evrace::detector {

class LatestWindowQueue {
 public:
  explicit LatestWindowQueue(bool reset_on_drop = true, bool lossless = false)
      : reset_on_drop_(reset_on_drop), lossless_(lossless) {}

  void put(WindowJob job);
  // The pending window, waiting up to `timeout`; empty on timeout or once closed.
  std::optional<WindowJob> take(std::chrono::nanoseconds timeout);
  void close();  // wakes the waiter; later take() calls return at once

  uint64_t dropped() const;
  uint64_t put_count() const;

 private:
  const bool reset_on_drop_;
  const bool lossless_;
  mutable std::mutex mutex_;
  std::condition_variable ready_;
  std::condition_variable taken_;  // lossless: put() waits for this
  std::optional<WindowJob> pending_;
  bool closed_ = false;
  uint64_t dropped_ = 0;
  uint64_t puts_ = 0;
};

}  // namespace evrace::detector
