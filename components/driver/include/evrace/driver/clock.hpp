#pragma once
// Host clock used for pacing and header stamps. Injectable so that pacing is unit-testable
// without sleeping.

#include <cstdint>

namespace evrace::driver {

class Clock {
 public:
  virtual ~Clock() = default;
  virtual int64_t now_ns() = 0;                   // ns since the Unix epoch (ROS system time)
  virtual void sleep_until_ns(int64_t t_ns) = 0;  // returns at or after t_ns
};

// std::chrono::system_clock: what ROS 2 stamps with, and what a subscriber on the same host
// compares against to measure latency.
class SystemClock final : public Clock {
 public:
  int64_t now_ns() override;
  void sleep_until_ns(int64_t t_ns) override;
};

// A clock for tests: time moves only when slept on or advanced.
class FakeClock final : public Clock {
 public:
  explicit FakeClock(int64_t start_ns = 0) : now_(start_ns) {}
  int64_t now_ns() override { return now_; }
  void sleep_until_ns(int64_t t_ns) override {
    ++sleeps_;
    if (t_ns > now_) {
      now_ = t_ns;
    }
  }
  void advance_ns(int64_t dt_ns) { now_ += dt_ns; }
  int sleeps() const { return sleeps_; }

 private:
  int64_t now_;
  int sleeps_ = 0;
};

}  // namespace evrace::driver
