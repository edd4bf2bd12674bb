#pragma once
// Seeded random numbers with a fixed algorithm (xoshiro256** seeded by splitmix64), so that the
// same seed gives the same scene and events on every standard library (std:: distributions are
// implementation-defined).

#include <cmath>
#include <cstdint>
#include <numbers>

namespace evrace::sim {

class Rng {
 public:
  explicit Rng(uint64_t seed) {
    for (uint64_t& s : state_) {
      seed += 0x9E3779B97F4A7C15ull;
      uint64_t z = seed;
      z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
      z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
      s = z ^ (z >> 31);
    }
  }
  uint64_t next() {
    const uint64_t result = rotl(state_[1] * 5, 7) * 9;
    const uint64_t t = state_[1] << 17;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= t;
    state_[3] = rotl(state_[3], 45);
    return result;
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // [0, 1)
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  uint64_t below(uint64_t n) { return n == 0 ? 0 : next() % n; }  // bias negligible for small n
  double normal() {  // Box-Muller, one value per call
    const double u1 = 1.0 - uniform();
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }
  double exponential(double rate) { return -std::log(1.0 - uniform()) / rate; }
  // Poisson count with mean `mean` (Knuth for small means, normal approximation above 64).
  uint64_t poisson(double mean) {
    if (mean <= 0) return 0;
    if (mean > 64) {
      const double v = std::floor(mean + std::sqrt(mean) * normal() + 0.5);
      return v < 0 ? 0 : static_cast<uint64_t>(v);
    }
    const double limit = std::exp(-mean);
    uint64_t k = 0;
    double p = uniform();
    while (p > limit) {
      ++k;
      p *= uniform();
    }
    return k;
  }

 private:
  static uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  uint64_t state_[4];
};

}  // namespace evrace::sim
