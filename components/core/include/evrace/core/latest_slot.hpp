#pragma once
// Latest-wins hand-over from a DDS listener thread to a worker: put() replaces whatever the worker
// has not taken yet (counted as overwritten), take() returns the newest value once.

#include <cstdint>
#include <mutex>
#include <optional>
#include <utility>

namespace evrace::core {

template <typename T>
class LatestSlot {
 public:
  void put(T value) {
    std::lock_guard lock(mutex_);
    if (value_) ++overwritten_;
    value_ = std::move(value);
  }

  std::optional<T> take() {
    std::lock_guard lock(mutex_);
    std::optional<T> out = std::move(value_);
    value_.reset();
    return out;
  }

  // Values replaced before anyone took them: the sensor-stream "drops" of this slot.
  std::uint64_t overwritten() const {
    std::lock_guard lock(mutex_);
    return overwritten_;
  }

 private:
  mutable std::mutex mutex_;
  std::optional<T> value_;
  std::uint64_t overwritten_ = 0;
};

}  // namespace evrace::core
