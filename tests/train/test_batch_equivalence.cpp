// A batch of lanes must be the same computation as each lane alone (eval mode: batch norm uses
// its running statistics, so the batch cannot mix lanes). Guards the batch index through every
// layer: a lane's outputs depending on another lane would pair inputs with the wrong labels.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "evrace/events/event.hpp"
#include "evrace/train/detector_model.hpp"

namespace evrace::train {
namespace {

std::vector<events::Event> random_window(uint32_t seed, int n) {
  std::mt19937 rng(seed);
  std::vector<events::Event> w;
  // A blob at a seed-dependent place, so lanes differ in where their events are.
  const int cx = 20 + static_cast<int>(rng() % 200), cy = 20 + static_cast<int>(rng() % 140);
  for (int i = 0; i < n; ++i) {
    events::Event e;
    e.t_ns = int64_t{1000} * i;
    e.x = static_cast<uint16_t>(std::clamp(cx + static_cast<int>(rng() % 41) - 20, 0, 239));
    e.y = static_cast<uint16_t>(std::clamp(cy + static_cast<int>(rng() % 41) - 20, 0, 179));
    e.p = static_cast<uint8_t>(rng() & 1);
    w.push_back(e);
  }
  return w;
}

void expect_rows_equal_single(const std::string& architecture) {
  DetectorModel batched(architecture, model_preset("tiny"));
  batched.model().initialize(3);
  const events::PlaneMapping mapping({240, 180});
  std::vector<std::vector<events::Event>> windows;
  for (uint32_t s = 0; s < 3; ++s) windows.push_back(random_window(s + 1, 800));
  std::vector<const std::vector<events::Event>*> ptrs;
  std::vector<const events::PlaneMapping*> maps;
  for (const auto& w : windows) {
    ptrs.push_back(&w);
    maps.push_back(&mapping);
  }
  nn::RunOptions run;
  const nn::Tensor all = batched.forward(make_batch_input(ptrs, maps), {true, true, true}, run);
  for (size_t l = 0; l < windows.size(); ++l) {
    DetectorModel single(architecture, model_preset("tiny"));
    single.model().initialize(3);
    const nn::Tensor one = single.forward(make_batch_input({&windows[l]}, {&mapping}), {true}, run);
    ASSERT_EQ(one.values.cols(), all.values.cols());
    for (Eigen::Index k = 0; k < one.values.cols(); ++k) {
      EXPECT_NEAR(all.values(static_cast<Eigen::Index>(l), k), one.values(0, k), 1e-4)
          << architecture << " lane " << l << " output " << k;
    }
  }
}

TEST(BatchEquivalence, GivenThreeDifferentLanes_WhenSparseVggRunsThemBatched_ThenEachRowEqualsThatLaneAlone) {
  expect_rows_equal_single("sparse_vgg");
}

TEST(BatchEquivalence, GivenThreeDifferentLanes_WhenRecurrentDetectorRunsThemBatched_ThenEachRowEqualsThatLaneAlone) {
  expect_rows_equal_single("recurrent_detector");
}

}  // namespace
}  // namespace evrace::train
