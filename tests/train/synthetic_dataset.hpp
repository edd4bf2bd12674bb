#pragma once
// A fast synthetic N-AU-DR recording for the training tests: one square gate frame moving across
// a 240 x 180 sensor (bouncing off the borders), its edge events (ON on the leading edges, OFF on
// the trailing ones) plus uniform noise, and the exact box of the frame at every label tick,
// written as <stem>_td.dat + <stem>_bbox.npy.

#include <cstdint>
#include <filesystem>
#include <string>

namespace evrace::train::testing {

struct SyntheticOptions {
  uint64_t seed = 1;
  int64_t duration_us = 200'000;
  int64_t tick_us = 5'000;        // one truth box per tick
  int32_t events_per_tick = 1'000;
  double noise_fraction = 0.1;
  bool with_gate = true;          // false: noise only, no boxes
};

// Writes folder/<stem>_td.dat and folder/<stem>_bbox.npy (creates the folder).
void write_synthetic_recording(const std::filesystem::path& folder, const std::string& stem,
                               const SyntheticOptions& options);

// A data set folder with train/ val/ test/ splits of n_train, n_val, n_test recordings.
void write_synthetic_dataset(const std::filesystem::path& root, int n_train, int n_val, int n_test,
                             SyntheticOptions options);

// A fresh temporary folder for one test (removed first if it exists).
std::filesystem::path fresh_temp_dir(const std::string& name);

}  // namespace evrace::train::testing
