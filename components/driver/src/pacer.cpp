#include "evrace/driver/pacer.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/core.h>

namespace evrace::driver {

namespace {
constexpr int64_t kStopCheckNs = 20'000'000;
}

std::optional<PaceMode> parse_pace_mode(std::string_view name) {
  if (name == "real_time") return PaceMode::RealTime;
  if (name == "rate") return PaceMode::Scaled;
  if (name == "afap") return PaceMode::AsFastAsPossible;
  return std::nullopt;
}

std::string_view pace_mode_name(PaceMode mode) {
  switch (mode) {
    case PaceMode::RealTime: return "real_time";
    case PaceMode::Scaled: return "rate";
    case PaceMode::AsFastAsPossible: return "afap";
  }
  return "?";
}

Pacer::Pacer(PaceMode mode, double rate, Clock& clock)
    : mode_(mode), rate_(mode == PaceMode::Scaled ? rate : 1.0), clock_(clock) {
  if (mode == PaceMode::Scaled && !(rate > 0.0 && rate <= 1000.0)) {
    throw std::invalid_argument(fmt::format("pacer: rate {} outside (0, 1000]", rate));
  }
}

void Pacer::reset() { anchored_ = false; }

int64_t Pacer::host_time_ns(int64_t sensor_t_ns) {
  if (mode_ == PaceMode::AsFastAsPossible) {
    return clock_.now_ns();
  }
  if (!anchored_) {
    anchored_ = true;
    host_anchor_ns_ = clock_.now_ns();
    sensor_anchor_ns_ = sensor_t_ns;
  }
  const double elapsed = static_cast<double>(sensor_t_ns - sensor_anchor_ns_) / rate_;
  return host_anchor_ns_ + static_cast<int64_t>(std::llround(elapsed));
}

bool Pacer::wait_until(int64_t sensor_due_ns, const std::atomic<bool>& stop) {
  last_lateness_ns_ = 0;
  if (mode_ == PaceMode::AsFastAsPossible) {
    return !stop.load();
  }
  const int64_t due = host_time_ns(sensor_due_ns);
  int64_t now = clock_.now_ns();
  while (now < due) {
    if (stop.load()) {
      return false;
    }
    clock_.sleep_until_ns(std::min(due, now + kStopCheckNs));
    now = clock_.now_ns();
  }
  last_lateness_ns_ = now - due;
  return !stop.load();
}

}  // namespace evrace::driver
