#include "evrace/driver/synthetic_source.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include <fmt/core.h>

namespace evrace::driver {

namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;
constexpr double kApproachPeriodS = 4.0;  // one gate approach, then the next gate appears far away
constexpr int64_t kPoseSliceUs = 100;

}  // namespace

void validate(const SyntheticConfig& config) {
  if (config.width < 32 || config.width > 2048 || config.height < 32 || config.height > 2048) {
    throw std::invalid_argument(fmt::format(
        "synthetic source: resolution {}x{} outside [32, 2048] px", config.width, config.height));
  }
  if (!(config.rate_eps >= 1e3 && config.rate_eps <= 1e8)) {
    throw std::invalid_argument(
        fmt::format("synthetic source: rate_eps {} outside [1e3, 1e8] events/s", config.rate_eps));
  }
  if (!(config.duration_s >= 0.0 && config.duration_s <= 1e6)) {
    throw std::invalid_argument(fmt::format(
        "synthetic source: duration_s {} outside [0, 1e6] s", config.duration_s));
  }
  if (!(config.noise_fraction >= 0.0 && config.noise_fraction <= 1.0)) {
    throw std::invalid_argument(fmt::format(
        "synthetic source: noise_fraction {} outside [0, 1]", config.noise_fraction));
  }
}

GatePose gate_pose(const SyntheticConfig& config, double t_s) {
  const double w = config.width;
  const double h = config.height;
  const double phase = std::fmod(t_s, kApproachPeriodS) / kApproachPeriodS;  // 0 far .. 1 close
  GatePose pose;
  pose.cx = 0.5 * w + 0.22 * w * std::sin(kTwoPi * t_s / 5.3);
  pose.cy = 0.5 * h + 0.18 * h * std::sin(kTwoPi * t_s / 3.7 + 1.0);
  pose.half_size = (0.06 + 0.40 * phase * phase) * h;
  return pose;
}

SyntheticSource::SyntheticSource(const SyntheticConfig& config) : config_(config) {
  validate(config_);
  total_events_ = static_cast<uint64_t>(std::floor(config_.duration_s * config_.rate_eps));
  rewind();
}

void SyntheticSource::rewind() {
  next_index_ = 0;
  rng_state_ = config_.seed ^ 0x9E3779B97F4A7C15ULL;
  pose_slice_ = -1;
}

std::string SyntheticSource::name() const {
  return fmt::format("synthetic gate {}x{} at {:.2f} Mev/s (seed {}{})", config_.width,
                     config_.height, config_.rate_eps / 1e6, config_.seed,
                     config_.duration_s > 0 ? fmt::format(", {} s", config_.duration_s)
                                            : std::string(", endless"));
}

// splitmix64: tiny, fast and identical on every platform (std distributions are not).
uint64_t SyntheticSource::next_random() {
  uint64_t z = (rng_state_ += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

double SyntheticSource::uniform() {
  return static_cast<double>(next_random() >> 11) * 0x1.0p-53;
}

bool SyntheticSource::read(std::vector<events::Event>& out, size_t max_events) {
  out.clear();
  uint64_t end = next_index_ + max_events;
  if (total_events_ > 0 && end > total_events_) {
    end = total_events_;
  }
  if (next_index_ >= end) {
    return false;
  }
  out.reserve(end - next_index_);
  const double us_per_event = 1e6 / config_.rate_eps;
  for (; next_index_ < end; ++next_index_) {
    // Evenly spaced in time, quantised to whole microseconds like a real sensor's clock.
    const auto t_us = static_cast<int64_t>(std::floor(static_cast<double>(next_index_) * us_per_event));
    out.push_back(make_event(t_us));
  }
  return true;
}

events::Event SyntheticSource::make_event(int64_t t_us) {
  const int64_t slice = t_us / kPoseSliceUs;
  if (slice != pose_slice_) {
    pose_slice_ = slice;
    const double t_s = static_cast<double>(slice * kPoseSliceUs) * 1e-6;
    constexpr double kDt = 1e-3;
    pose_ = gate_pose(config_, t_s);
    const GatePose later = gate_pose(config_, t_s + kDt);
    zoom_speed_ = (later.half_size - pose_.half_size) / kDt;
    drift_x_ = (later.cx - pose_.cx) / kDt;
    drift_y_ = (later.cy - pose_.cy) / kDt;
  }

  events::Event e;
  e.t_ns = t_us * 1000;
  const double w = config_.width;
  const double h = config_.height;
  if (uniform() >= config_.noise_fraction) {
    // A point on one of the frame's edges: the outer or inner border of the ring, or a boundary
    // between two checker cells across the ring. Cells are as long as the ring is wide.
    const double outer = pose_.half_size;
    const double ring = 0.25 * outer;
    const int side = static_cast<int>(next_random() & 3U);  // 0 top, 1 right, 2 bottom, 3 left
    double along = (2.0 * uniform() - 1.0) * outer;   // position along the side
    double across = 0;                                      // distance inward from the outer edge
    bool cell_white = false;
    bool leading = false;
    const double pick = uniform();
    const int cell = static_cast<int>(std::floor((along + outer) / ring));
    if (pick < 0.7) {
      const bool inner_edge = pick < 0.35;
      across = inner_edge ? ring : 0.0;
      cell_white = (cell + side) % 2 == 0;
      // Zooming in moves the outer border outward (the cell's colour arrives) and the inner one too.
      leading = zoom_speed_ >= 0.0;
    } else {
      across = uniform() * ring;
      along = -outer + ring * std::round((along + outer) / ring);  // snap to a cell boundary
      cell_white = (cell + side) % 2 == 0;
      leading = (side % 2 == 0 ? drift_x_ : drift_y_) >= 0.0;
    }
    double px = 0;
    double py = 0;
    switch (side) {
      case 0: px = pose_.cx + along; py = pose_.cy - outer + across; break;
      case 1: px = pose_.cx + outer - across; py = pose_.cy + along; break;
      case 2: px = pose_.cx - along; py = pose_.cy + outer - across; break;
      default: px = pose_.cx - outer + across; py = pose_.cy - along; break;
    }
    // One pixel of blur so the edge looks like a sensor's, not a rasteriser's.
    px += uniform() * 2.0 - 1.0;
    py += uniform() * 2.0 - 1.0;
    if (px >= 0.0 && py >= 0.0 && px < w && py < h) {
      e.x = static_cast<uint16_t>(px);
      e.y = static_cast<uint16_t>(py);
      e.p = (cell_white == leading) ? 1 : 0;
      return e;
    }
  }
  // Background noise, and edge points that fell outside the view (keeps the rate exact).
  const uint64_t r = next_random();
  e.x = static_cast<uint16_t>((r & 0xFFFFFFFFULL) % config_.width);
  e.y = static_cast<uint16_t>(((r >> 32) & 0x7FFFFFFFULL) % config_.height);
  e.p = static_cast<uint8_t>(r >> 63);
  return e;
}

}  // namespace evrace::driver
