// The smoke recipe: a tiny network trained on a tiny synthetic data set must lower its loss by a
// clear factor and reach an AP well above the untrained network's (fixed seed, both cores).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

#include "evrace/train/evaluator.hpp"
#include "evrace/train/trainer.hpp"
#include "synthetic_dataset.hpp"

namespace evrace::train {
namespace {

namespace fs = std::filesystem;

double mean_loss(const std::vector<LossRecord>& l, size_t from, size_t to) {
  double s = 0;
  for (size_t i = from; i < to; ++i) s += l[i].total;
  return s / static_cast<double>(to - from);
}

TEST(SmokeRecipe, GivenATinyNetworkAndSyntheticGates_WhenTrained_ThenLossFallsAndApRisesWellAboveUntrained) {
  const auto t0 = std::chrono::steady_clock::now();
  const fs::path data = testing::fresh_temp_dir("smoke_data");
  testing::SyntheticOptions so;
  so.duration_us = 100'000;  // 20,000 events: 10 windows of 2,000
  testing::write_synthetic_dataset(data, 64, 0, 4, so);

  TrainOptions o;
  o.stage = Stage::kSimVgg;
  o.data = data;
  o.out = testing::fresh_temp_dir("smoke_run");
  o.config = model_preset("tiny");
  o.lanes = 8;
  o.window.window_events = 2'000;
  o.windows = 8 * 1000;
  o.learning_rate = 3e-3;  // 30x the paper's: the recipe must learn in 1,000 updates
  o.threads = 2;
  o.seed = 11;
  const TrainResult r = run_training(o);
  ASSERT_TRUE(r.finished);
  const size_t n = r.losses.size();
  ASSERT_EQ(n, 1000u);
  const double first = mean_loss(r.losses, 0, 10);
  const double last = mean_loss(r.losses, n - 10, n);

  EvalOptions eo;
  eo.windows = o.window;
  const auto test = scan_recordings(data / "test");
  LaneModel untrained("sparse_vgg", o.config);
  untrained.model().initialize(o.seed);
  detector::DetectorModel untrained_detector(untrained.model(), 2, "untrained");
  const EvalReport before = evaluate(untrained_detector, test, eo, "untrained");
  const EvalReport after = evaluate(*detector::load_detector_model(o.out / "model.evnn", 2), test, eo, "trained");
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("smoke recipe: loss %.4f -> %.4f, AP %.3f -> %.3f (TP %lld FP %lld), %.1f s\n", first, last,
              std::isnan(before.overall.ap) ? 0.0 : before.overall.ap, after.overall.ap,
              static_cast<long long>(after.overall.true_positives), static_cast<long long>(after.overall.false_positives),
              seconds);
  // Measured on the dev VM: loss 17.4 -> 0.20, AP 0.00 -> 0.33 (24 of 40 truth boxes found).
  EXPECT_LT(last, first / 10.0);
  const double ap_before = std::isnan(before.overall.ap) ? 0.0 : before.overall.ap;
  EXPECT_LT(ap_before, 0.05);
  EXPECT_GT(after.overall.ap, 0.2);
  EXPECT_GT(after.overall.ap, ap_before + 0.15);
}

}  // namespace
}  // namespace evrace::train
