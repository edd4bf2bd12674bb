#pragma once
// Releases packets at the pace of their sensor time: real time, scaled by a rate factor, or as
// fast as possible. Defines the host time that goes into header.stamp.

#include <atomic>
#include <cstdint>
#include <optional>
#include <string_view>

#include "evrace/driver/clock.hpp"

namespace evrace::driver {

enum class PaceMode { RealTime, Scaled, AsFastAsPossible };

std::optional<PaceMode> parse_pace_mode(std::string_view name);  // "real_time", "rate", "afap"
std::string_view pace_mode_name(PaceMode mode);

// The first sensor time asked about is anchored to the clock's now; afterwards
//   host(t) = host_anchor + (t - sensor_anchor) / rate      (rate = 1 in real time).
// As fast as possible, host(t) is simply the clock's now when asked.
class Pacer {
 public:
  // rate: playback speed factor, used in Scaled mode only; must be in (0, 1000].
  Pacer(PaceMode mode, double rate, Clock& clock);

  int64_t host_time_ns(int64_t sensor_t_ns);
  // Blocks until the host time of sensor_due_ns; returns false without waiting the rest if stop
  // becomes true. Sleeps in slices so that a stop request is seen within 20 ms.
  bool wait_until(int64_t sensor_due_ns, const std::atomic<bool>& stop);
  // How late the last wait_until returned relative to its due host time (0 if on time).
  int64_t last_lateness_ns() const { return last_lateness_ns_; }
  void reset();  // forget the anchor

  PaceMode mode() const { return mode_; }
  double rate() const { return rate_; }

 private:
  PaceMode mode_;
  double rate_;
  Clock& clock_;
  bool anchored_ = false;
  int64_t host_anchor_ns_ = 0;
  int64_t sensor_anchor_ns_ = 0;
  int64_t last_lateness_ns_ = 0;
};

}  // namespace evrace::driver
