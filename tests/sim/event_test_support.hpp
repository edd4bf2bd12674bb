#pragma once
// Helpers for the event-model tests: a noise-free configuration and uniform images.

#include <cmath>
#include <vector>

#include "evrace/sim/event_model.hpp"

namespace evrace::sim::test {

inline EventModelConfig ideal_config() {
  EventModelConfig c;
  c.threshold_sigma = 0;
  c.refractory_s = 0;
  c.cutoff_hz = 0;
  c.leak_rate_hz = 0;
  c.shot_noise_rate_hz = 0;
  c.hot_pixel_fraction = 0;
  c.max_event_rate_eps = 0;
  return c;
}

inline std::vector<float> uniform_image(size_t pixels, double intensity) {
  return std::vector<float>(pixels, static_cast<float>(intensity));
}

}  // namespace evrace::sim::test
