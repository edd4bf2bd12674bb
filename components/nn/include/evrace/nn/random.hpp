#pragma once
// Seeded random numbers that are the same on every platform: std::mt19937_64's sequence is fixed
// by the standard, but std::normal_distribution is not (libstdc++ and libc++ differ), so normals
// come from our own Box-Muller transform.

#include <cstdint>
#include <random>

#include "evrace/nn/tensor.hpp"

namespace evrace::nn {

class Random {
 public:
  explicit Random(uint64_t seed) : engine_(seed) {}

  // Uniform in [0, 1) with 53 random bits.
  double uniform();
  // Standard normal (Box-Muller; both values of each pair are used).
  double normal();

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;
  double spare_ = 0.0;
};

// Fills m with normal(0, stddev) values in row-major order.
void fill_normal(Matrix& m, Random& rng, double stddev);

}  // namespace evrace::nn
