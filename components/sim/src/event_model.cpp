#include "evrace/sim/event_model.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "event_kernels.hpp"
#include "evrace/sim/simd.hpp"

namespace evrace::sim {

namespace {

// ln(x) for x > 0, |error| < 1e-7: x = m 2^e with m in [sqrt(1/2), sqrt(2)), then the atanh
// series of m. About 4x faster than std::log and the same on every platform.
inline float fast_ln(float x) {
  uint32_t bits = std::bit_cast<uint32_t>(x);
  int e = static_cast<int>((bits >> 23) & 0xff) - 127;
  bits = (bits & 0x007fffffu) | 0x3f800000u;  // m in [1, 2)
  float m = std::bit_cast<float>(bits);
  if (m > 1.41421356f) {
    m *= 0.5f;
    ++e;
  }
  const float s = (m - 1.0f) / (m + 1.0f);
  const float s2 = s * s;
  const float series = s * (2.0f + s2 * (2.0f / 3.0f + s2 * (0.4f + s2 * (2.0f / 7.0f))));
  return static_cast<float>(e) * 0.693147181f + series;
}

void check(double value, double lo, double hi, const char* name) {
  if (!(value >= lo && value <= hi)) {
    throw std::invalid_argument(
        fmt::format("event model {} = {} is out of range [{}, {}]", name, value, lo, hi));
  }
}

}  // namespace

void validate(const EventModelConfig& c) {
  check(c.threshold_on, 0.01, 2, "threshold_on");
  check(c.threshold_off, 0.01, 2, "threshold_off");
  check(c.threshold_sigma, 0, 0.5, "threshold_sigma");
  check(c.threshold_min, 0.001, 2, "threshold_min");
  check(c.refractory_s, 0, 0.1, "refractory_s");
  check(c.lin_log_dn, 0.01, 255, "lin_log_dn");
  check(c.cutoff_hz, 0, 1e5, "cutoff_hz");
  check(c.cutoff_bright_dn, 0.01, 1e5, "cutoff_bright_dn");
  check(c.cutoff_min_ratio, 0.001, 1, "cutoff_min_ratio");
  check(c.leak_rate_hz, 0, 10, "leak_rate_hz");
  check(c.leak_rate_sigma, 0, 1, "leak_rate_sigma");
  check(c.shot_noise_rate_hz, 0, 100, "shot_noise_rate_hz");
  check(c.shot_bright_dn, 0.01, 1e5, "shot_bright_dn");
  check(c.shot_dim_gain_max, 1, 1000, "shot_dim_gain_max");
  check(c.hot_pixel_fraction, 0, 0.1, "hot_pixel_fraction");
  check(c.hot_pixel_rate_hz, 0, 1e5, "hot_pixel_rate_hz");
  check(c.max_event_rate_eps, 0, 1e10, "max_event_rate_eps");
  check(c.rate_bucket_s, 1e-6, 1, "rate_bucket_s");
}

EventModel::EventModel(uint32_t width, uint32_t height, const EventModelConfig& config,
                       uint64_t seed)
    : width_(width), height_(height), config_(config), seed_(seed), noise_rng_(seed ^ 0x5eedull) {
  validate(config);
  lanes_ = resolve_simd_lanes(config.simd_lanes, "event model");
  if (width == 0 || height == 0 || width > 16384 || height > 16384) {
    throw std::invalid_argument(fmt::format("event model size {}x{} is not valid", width, height));
  }
  const size_t n = static_cast<size_t>(width) * height;
  c_on_.resize(n);
  c_off_.resize(n);
  leak_.resize(n);
  lp_.assign(n, 0.0f);
  ref_.assign(n, 0.0f);
  last_event_ns_.assign(n, INT64_MIN / 2);
  // Fixed pattern: thresholds and leak rates drawn once from the seed.
  Rng rng(seed);
  for (size_t i = 0; i < n; ++i) {
    c_on_[i] = static_cast<float>(
        std::max(config.threshold_min, config.threshold_on + config.threshold_sigma * rng.normal()));
    c_off_[i] = static_cast<float>(std::max(
        config.threshold_min, config.threshold_off + config.threshold_sigma * rng.normal()));
    const double rate =
        std::max(0.0, config.leak_rate_hz * (1.0 + config.leak_rate_sigma * rng.normal()));
    leak_[i] = static_cast<float>(rate * c_on_[i]);
  }
  const auto hot_count = static_cast<size_t>(std::llround(config.hot_pixel_fraction * static_cast<double>(n)));
  std::vector<uint8_t> taken(n, 0);
  while (hot_.size() < hot_count) {
    const auto idx = static_cast<uint32_t>(rng.below(n));
    if (taken[idx]) continue;
    taken[idx] = 1;
    hot_.push_back(HotPixel{idx, 0});
  }
  std::sort(hot_.begin(), hot_.end(),
            [](const HotPixel& a, const HotPixel& b) { return a.index < b.index; });
}

float EventModel::log_response(float intensity) const {
  const float t = static_cast<float>(config_.lin_log_dn);
  if (intensity >= t) return fast_ln(intensity);
  return fast_ln(t) + (intensity - t) / t;
}

void EventModel::reset(const float* intensity, int64_t t_ns) {
  const size_t n = lp_.size();
  Rng rng(seed_ ^ 0x1ea4ull);
  for (size_t i = 0; i < n; ++i) {
    lp_[i] = log_response(intensity[i]);
    // With leak, start each pixel at a random phase of its leak cycle (else all fire together).
    const float phase = config_.leak_rate_hz > 0 ? static_cast<float>(rng.uniform()) : 0.0f;
    ref_[i] = lp_[i] - phase * c_on_[i];
    last_event_ns_[i] = INT64_MIN / 2;
  }
  for (HotPixel& h : hot_) {
    h.next_ns = config_.hot_pixel_rate_hz > 0
                    ? t_ns + static_cast<int64_t>(
                                 std::llround(1e9 * noise_rng_.exponential(config_.hot_pixel_rate_hz)))
                    : INT64_MAX;
  }
  t_ns_ = t_ns;
  token_time_ns_ = t_ns;
  tokens_ = config_.max_event_rate_eps * config_.rate_bucket_s;
  started_ = true;
  last_max_change_ = 0;
}

void EventModel::emit_pixel(size_t i, double dt, int64_t t0_ns, float lp0, float lp1,
                            std::vector<events::Event>& out) {
  const double con = c_on_[i], coff = c_off_[i];
  const double slope = (static_cast<double>(lp1) - lp0) / dt + leak_[i];
  double d = static_cast<double>(lp0) - ref_[i];
  double tau = 0;
  double last = static_cast<double>(last_event_ns_[i] - t0_ns) * 1e-9;
  const double refr = config_.refractory_s;
  const auto x = static_cast<uint16_t>(i % width_);
  const auto y = static_cast<uint16_t>(i / width_);
  for (int guard = 0; guard < 100000; ++guard) {
    double tc;
    bool on;
    if (d >= con) {
      tc = tau;
      on = true;
    } else if (d <= -coff) {
      tc = tau;
      on = false;
    } else if (slope > 0) {
      tc = tau + (con - d) / slope;
      on = true;
    } else if (slope < 0) {
      tc = tau + (-coff - d) / slope;
      on = false;
    } else {
      break;
    }
    if (tc > dt) break;
    const double te = std::max(tc, last + refr);
    if (te > dt) break;  // still refractory at the end of the interval: decided next step
    if (te > tc) {
      const double de = d + slope * (te - tau);
      if (on ? de < con : de > -coff) {  // back within the thresholds: this crossing is lost
        ++stats_.refractory_lost;
        d = de;
        tau = te;
        continue;
      }
    }
    const int64_t t_ns = t0_ns + static_cast<int64_t>(std::llround(te * 1e9));
    out.push_back(events::Event{t_ns, x, y, static_cast<uint8_t>(on ? 1 : 0)});
    if (on) {
      ++stats_.on;
    } else {
      ++stats_.off;
    }
    last_event_ns_[i] = t_ns;
    last = te;
    tau = te;
    d = 0;  // reset: the pixel memorises the present level
  }
  const double d_end = d + slope * (dt - tau);
  ref_[i] = static_cast<float>(static_cast<double>(lp1) - d_end);
}

void EventModel::add_noise(const float* intensity, double dt, int64_t t0_ns,
                           std::vector<events::Event>& out) {
  const size_t n = lp_.size();
  const int64_t t1_ns = t0_ns + static_cast<int64_t>(std::llround(dt * 1e9));
  if (config_.shot_noise_rate_hz > 0) {
    // Thinning: candidates at the largest rate, each kept with probability rate(I) / max rate.
    const double gmax = config_.shot_dim_gain_max;
    const uint64_t candidates =
        noise_rng_.poisson(config_.shot_noise_rate_hz * gmax * static_cast<double>(n) * dt);
    for (uint64_t k = 0; k < candidates; ++k) {
      const size_t i = noise_rng_.below(n);
      const double level = std::max(static_cast<double>(intensity[i]), 1e-6);
      const double gain = std::clamp(config_.shot_bright_dn / level, 1.0, gmax);
      const double keep = noise_rng_.uniform() * gmax;
      const double when = 1.0 - noise_rng_.uniform();  // (0, 1]
      const bool on = noise_rng_.uniform() < 0.5;
      if (keep >= gain) continue;
      const int64_t t_ns = t0_ns + std::max<int64_t>(1, std::llround(when * dt * 1e9));
      out.push_back(events::Event{std::min(t_ns, t1_ns), static_cast<uint16_t>(i % width_),
                                  static_cast<uint16_t>(i / width_),
                                  static_cast<uint8_t>(on ? 1 : 0)});
      ++stats_.shot;
    }
  }
  for (HotPixel& h : hot_) {
    while (h.next_ns <= t1_ns) {
      out.push_back(events::Event{h.next_ns, static_cast<uint16_t>(h.index % width_),
                                  static_cast<uint16_t>(h.index / width_), 1});
      ++stats_.hot;
      h.next_ns += std::max<int64_t>(
          1, std::llround(1e9 * noise_rng_.exponential(config_.hot_pixel_rate_hz)));
    }
  }
}

namespace {

// LSD radix sort, 11 bits per pass over the bits the largest key uses (about 4 passes for a step's
// keys instead of a comparison sort's log2(n) ~ 11 levels). Stable, so equal keys keep order.
void radix_sort(std::vector<uint64_t>& keys, std::vector<uint64_t>& scratch) {
  if (keys.size() < 64) {
    std::sort(keys.begin(), keys.end());
    return;
  }
  uint64_t top = 0;
  for (const uint64_t k : keys) top |= k;
  scratch.resize(keys.size());
  constexpr int kBits = 11;
  constexpr size_t kBuckets = size_t{1} << kBits;
  for (int shift = 0; shift < 64 && (top >> shift) != 0; shift += kBits) {
    size_t count[kBuckets] = {};
    for (const uint64_t k : keys) ++count[(k >> shift) & (kBuckets - 1)];
    size_t sum = 0;
    for (size_t& c : count) {
      const size_t n = c;
      c = sum;
      sum += n;
    }
    for (const uint64_t k : keys) scratch[count[(k >> shift) & (kBuckets - 1)]++] = k;
    keys.swap(scratch);
  }
}

}  // namespace

void EventModel::sort_step_events(std::vector<events::Event>& ev, size_t first, int64_t t0_ns) {
  // By (t, y, x, p). An event fits one 64-bit key (time since the step's start: 30 bits, y and x:
  // 14 bits each, p: 1); the keys are radix sorted and the events rebuilt from them.
  const auto begin = ev.begin() + static_cast<long>(first);
  keys_.clear();
  bool packable = true;
  for (auto it = begin; it != ev.end(); ++it) {
    const int64_t dt = it->t_ns - t0_ns;
    if (dt < 0 || dt >= (int64_t{1} << 30)) {
      packable = false;
      break;
    }
    keys_.push_back(static_cast<uint64_t>(dt) << 29 | uint64_t{it->y} << 15 | uint64_t{it->x} << 1 |
                    uint64_t{it->p});
  }
  if (!packable) {  // a step over 1.07 s: the plain comparison
    std::sort(begin, ev.end(), [](const events::Event& a, const events::Event& b) {
      if (a.t_ns != b.t_ns) return a.t_ns < b.t_ns;
      if (a.y != b.y) return a.y < b.y;
      if (a.x != b.x) return a.x < b.x;
      return a.p < b.p;
    });
    return;
  }
  radix_sort(keys_, key_scratch_);
  auto it = begin;
  for (const uint64_t k : keys_) {
    *it++ = events::Event{t0_ns + static_cast<int64_t>(k >> 29),
                          static_cast<uint16_t>((k >> 1) & 0x3fff),    // x
                          static_cast<uint16_t>((k >> 15) & 0x3fff),   // y
                          static_cast<uint8_t>(k & 1)};
  }
}

void EventModel::limit_rate(std::vector<events::Event>& ev, size_t first) {
  const double rate = config_.max_event_rate_eps;
  if (rate <= 0) return;
  const double cap = rate * config_.rate_bucket_s;
  size_t keep = first;
  for (size_t k = first; k < ev.size(); ++k) {
    tokens_ = std::min(cap, tokens_ + rate * 1e-9 * static_cast<double>(ev[k].t_ns - token_time_ns_));
    token_time_ns_ = ev[k].t_ns;
    if (tokens_ >= 1.0) {
      tokens_ -= 1.0;
      ev[keep++] = ev[k];
    } else {
      ++stats_.dropped_rate;
    }
  }
  ev.resize(keep);
}

void EventModel::step(const float* intensity, int64_t t_ns, std::vector<events::Event>& out) {
  if (!started_) throw std::invalid_argument("event model: step() before reset()");
  if (t_ns <= t_ns_) {
    throw std::invalid_argument(
        fmt::format("event model: sample time {} ns does not follow {} ns", t_ns, t_ns_));
  }
  const double dt = static_cast<double>(t_ns - t_ns_) * 1e-9;
  const int64_t t0_ns = t_ns_;
  const size_t first = out.size();
  const size_t n = lp_.size();
  const bool filter = config_.cutoff_hz > 0;
  const float a_max = static_cast<float>(2.0 * std::numbers::pi * config_.cutoff_hz * dt);
  const float inv_bright = static_cast<float>(1.0 / config_.cutoff_bright_dn);
  const float min_ratio = static_cast<float>(config_.cutoff_min_ratio);
  // One pass: photoreceptor output at this sample, then the threshold test; most pixels take
  // the fast path (D stays strictly within the thresholds at both ends of the linear segment).
  lp_next_.resize(n);
  float* next = lp_next_.data();
  const auto leak_dt = static_cast<float>(dt);
  float max_change = 0;
  size_t i = 0;
  if (lanes_ > 1) {
    // The lanes write next[] and the quiet pixels' drift; the others are resolved here, in pixel
    // order as in the scalar loop (the same events in the same order).
    const kernels::LogStep ls{intensity, lp_.data(), next, ref_.data(), leak_.data(),
                              c_on_.data(), c_off_.data(), static_cast<float>(config_.lin_log_dn),
                              fast_ln(static_cast<float>(config_.lin_log_dn)), a_max, inv_bright,
                              min_ratio, leak_dt, filter};
    busy_.resize(n);
    size_t n_busy = 0;
    i = kernels::log_step(lanes_, ls, n, max_change, busy_.data(), n_busy);
    for (size_t k = 0; k < n_busy; ++k) {
      const size_t p = busy_[k];
      emit_pixel(p, dt, t0_ns, lp_[p], next[p], out);
    }
  }
  for (; i < n; ++i) {
    const float target = log_response(intensity[i]);
    const float lp0 = lp_[i];
    float lp1 = target;
    if (filter) {
      const float a = a_max * std::clamp(intensity[i] * inv_bright, min_ratio, 1.0f);
      lp1 = (lp0 + a * target) / (1.0f + a);
    }
    next[i] = lp1;
    max_change = std::max(max_change, std::fabs(lp1 - lp0));
    const float d0 = lp0 - ref_[i];
    const float d1 = lp1 - ref_[i] + leak_[i] * leak_dt;
    if (d0 < c_on_[i] && d1 < c_on_[i] && d0 > -c_off_[i] && d1 > -c_off_[i]) {
      ref_[i] -= leak_[i] * leak_dt;  // the leak drift, nothing else
      continue;
    }
    emit_pixel(i, dt, t0_ns, lp0, lp1, out);
  }
  lp_.swap(lp_next_);
  add_noise(intensity, dt, t0_ns, out);
  sort_step_events(out, first, t0_ns);
  limit_rate(out, first);
  last_max_change_ = max_change;
  t_ns_ = t_ns;
  ++stats_.steps;
}

}  // namespace evrace::sim
