#pragma once
// DVS pixel model (ESIM / v2e grade, SPEC.md section 8), stepped with intensity images.
//
// Per pixel, at each sample time t_k with intensity I (sensor grey levels, linear):
//   log response (lin-log): L(I) = ln I for I >= T, else ln T + (I - T) / T   (T = lin_log_dn;
//                            the tangent continuation keeps L smooth and finite at I = 0)
//   photoreceptor low-pass: lp_k = (lp_{k-1} + a L) / (1 + a), a = 2 pi f_c dt (backward Euler),
//                            f_c = cutoff_hz * clamp(I / cutoff_bright_dn, cutoff_min_ratio, 1)
//                            (cutoff_hz = 0 turns the filter off: lp = L)
//   difference to the memorised reference: D(t) = lp(t) - ref + r_leak (t - t_ref), with lp linear
//                            between samples and the leak drift r_leak = leak_rate * C_on(pixel)
//   events: ON when D reaches C_on(pixel), OFF when D reaches -C_off(pixel); the crossing time is
//                            interpolated on the linear segment; the pixel then resets (D = 0 at
//                            the event time), so a step of n thresholds gives n events spread over
//                            the interval; an event that would fall within refractory_s of the
//                            pixel's previous event waits for the end of the refractory period
//                            and fires then only if D is still beyond the threshold (the excess is
//                            lost in the reset, as in the real pixel).
//   thresholds: C_on(pixel) = threshold_on + threshold_sigma * N(0,1), same for OFF, fixed per
//                            pixel for the life of the model, at least threshold_min.
//   shot noise: Poisson per pixel, rate shot_noise_rate_hz * clamp(shot_bright_dn / I, 1,
//                            shot_dim_gain_max), random polarity; does not touch the reference.
//   hot pixels: hot_pixel_fraction of the pixels fire ON events as a Poisson process at
//                            hot_pixel_rate_hz.
//   bus limit: a token bucket of max_event_rate_eps (burst capacity rate * rate_bucket_s) drops
//                            events in time order beyond the rate and counts them.
// Output of a step: the events in (t_prev, t], sorted by (t, y, x, p). Same seed and inputs give
// the same events, bit for bit.

#include <cstdint>
#include <vector>

#include "evrace/events/event.hpp"
#include "evrace/sim/random.hpp"

namespace evrace::sim {

struct EventModelConfig {
  double threshold_on = 0.25;        // [log units] 0.01..2
  double threshold_off = 0.25;       // [log units] 0.01..2
  double threshold_sigma = 0.03;     // [log units] per-pixel mismatch, 0..0.5
  double threshold_min = 0.01;       // [log units] floor after mismatch
  double refractory_s = 0.5e-3;      // [s] 0..0.1
  double lin_log_dn = 5.0;           // [grey levels] linear below this, 0.01..255
  double cutoff_hz = 300.0;          // [Hz] photoreceptor bandwidth in bright light; 0 = no filter
  double cutoff_bright_dn = 100.0;   // [grey levels] intensity from which the full bandwidth holds
  double cutoff_min_ratio = 0.02;    // smallest f_c / cutoff_hz in the dark, 0.001..1
  double leak_rate_hz = 0.05;        // [Hz/pixel] leak ON events, 0..10
  double leak_rate_sigma = 0.1;      // relative per-pixel spread of the leak rate, 0..1
  double shot_noise_rate_hz = 0.05;  // [Hz/pixel] in bright light, 0..100
  double shot_bright_dn = 100.0;     // [grey levels] above this the shot rate is nominal
  double shot_dim_gain_max = 20.0;   // largest dim-light gain of the shot rate, 1..1000
  double hot_pixel_fraction = 1e-4;  // share of hot pixels, 0..0.1
  double hot_pixel_rate_hz = 50.0;   // [Hz] per hot pixel, 0..1e5
  double max_event_rate_eps = 12e6;  // [events/s] sensor bus limit (DAVIS240: about 12 Mev/s); 0 = none
  double rate_bucket_s = 1e-3;       // [s] burst the bus absorbs at the limit rate
  int simd_lanes = 0;  // pixel-loop width (simd.hpp): 0 = widest, 1, 4 or 8; bit-identical results
};

// Throws std::invalid_argument naming the first parameter out of its range.
void validate(const EventModelConfig& config);

struct EventModelStats {
  uint64_t steps = 0;
  uint64_t on = 0;         // emitted signal+leak ON events
  uint64_t off = 0;        // emitted signal OFF events
  uint64_t shot = 0;       // emitted shot-noise events
  uint64_t hot = 0;        // emitted hot-pixel events
  uint64_t refractory_lost = 0;  // crossings that expired within the refractory period
  uint64_t dropped_rate = 0;     // events dropped by the bus limit
};

class EventModel {
 public:
  EventModel(uint32_t width, uint32_t height, const EventModelConfig& config, uint64_t seed);

  // Sets the references from the first image (no events). `intensity` has width * height values.
  void reset(const float* intensity, int64_t t_ns);
  // Appends the events of (previous sample time, t_ns] to `out`, sorted. Requires reset() first
  // and t_ns greater than the previous sample time (else std::invalid_argument).
  void step(const float* intensity, int64_t t_ns, std::vector<events::Event>& out);

  // Largest |change| of any pixel's filtered log intensity over the last step (adaptive sampling).
  double last_max_log_change() const { return last_max_change_; }
  int64_t time_ns() const { return t_ns_; }
  const EventModelStats& stats() const { return stats_; }
  float log_response(float intensity) const;  // L(I) above
  float threshold_on_at(size_t pixel) const { return c_on_[pixel]; }
  float threshold_off_at(size_t pixel) const { return c_off_[pixel]; }

 private:
  void emit_pixel(size_t i, double dt_s, int64_t t0_ns, float lp0, float lp1,
                  std::vector<events::Event>& out);
  void add_noise(const float* intensity, double dt_s, int64_t t0_ns,
                 std::vector<events::Event>& out);
  void limit_rate(std::vector<events::Event>& events, size_t first);
  void sort_step_events(std::vector<events::Event>& events, size_t first, int64_t t0_ns);

  uint32_t width_, height_;
  EventModelConfig config_;
  uint64_t seed_;
  std::vector<float> c_on_, c_off_, leak_, lp_, ref_, lp_next_;
  std::vector<int64_t> last_event_ns_;
  std::vector<uint64_t> keys_, key_scratch_;  // packed events of one step, for the sort
  std::vector<uint32_t> busy_;  // pixels the lanes left to emit_pixel
  int lanes_ = 1;               // resolved simd_lanes
  struct HotPixel {
    uint32_t index;
    int64_t next_ns;
  };
  std::vector<HotPixel> hot_;
  Rng noise_rng_;
  bool started_ = false;
  int64_t t_ns_ = 0;
  double tokens_ = 0;
  int64_t token_time_ns_ = 0;
  double last_max_change_ = 0;
  EventModelStats stats_;
};

}  // namespace evrace::sim
