#pragma once
// The embedded default recording: a deterministic synthetic event stream of a racing gate (a square
// frame with checkered edges drifting and zooming across the view, as when a drone approaches gate
// after gate) plus uniform background noise. It stands in for a camera until the simulator exists;
// it is not a sensor model.

#include <cstdint>

#include "evrace/driver/event_source.hpp"

namespace evrace::driver {

struct SyntheticConfig {
  uint32_t width = 240;            // px (DAVIS240)
  uint32_t height = 180;           // px
  double rate_eps = 1.5e6;         // events per second of sensor time (DAVIS-like 1-2 Mev/s)
  double duration_s = 0.0;         // 0 = endless
  uint64_t seed = 1;               // same seed, same stream
  double noise_fraction = 0.05;    // share of events that are uniform background noise
};

// Throws std::invalid_argument naming the bad field and value.
void validate(const SyntheticConfig& config);

// Gate pose at a time: centre and outer half size in pixels.
struct GatePose {
  double cx = 0;
  double cy = 0;
  double half_size = 0;
};
GatePose gate_pose(const SyntheticConfig& config, double t_s);

class SyntheticSource : public EventSource {
 public:
  explicit SyntheticSource(const SyntheticConfig& config);

  events::Resolution resolution() const override { return {config_.width, config_.height}; }
  bool read(std::vector<events::Event>& out, size_t max_events) override;
  void rewind() override;
  std::string name() const override;

  const SyntheticConfig& config() const { return config_; }

 private:
  events::Event make_event(int64_t t_us);
  uint64_t next_random();
  double uniform();  // [0, 1)

  SyntheticConfig config_;
  uint64_t total_events_ = 0;  // 0 = endless
  uint64_t next_index_ = 0;
  uint64_t rng_state_ = 0;
  // Pose and edge motion are computed once per 100 us slice, not per event.
  int64_t pose_slice_ = -1;
  GatePose pose_;
  double zoom_speed_ = 0;  // px/s of the half size; > 0 while approaching
  double drift_x_ = 0;     // px/s of the centre
  double drift_y_ = 0;
};

}  // namespace evrace::driver
