// FeatureCache (feature_cache.hpp): a frozen backbone's output of every window, computed once in
// eval mode and gathered per lane into one batch.
#include <gtest/gtest.h>

#include "evrace/train/dataset.hpp"
#include "evrace/train/lane_model.hpp"
#include "evrace/train/feature_cache.hpp"
#include "synthetic_dataset.hpp"

namespace evrace::train {
namespace {

TEST(FeatureCache, GivenRecordings_WhenBuiltAndGathered_ThenEachLaneHoldsItsWindowsBackboneOutput) {
  const auto root = testing::fresh_temp_dir("feature_cache_data");
  testing::SyntheticOptions so;
  so.duration_us = 30'000;  // 3 windows of 2,000 events
  testing::write_synthetic_dataset(root, 2, 0, 0, so);
  const std::vector<Recording> recordings = scan_recordings(root / "train");
  ASSERT_EQ(recordings.size(), 2U);
  WindowOptions wo;
  wo.window_events = 2'000;
  LaneModel model("recurrent_detector", model_preset("tiny"));
  model.model().initialize(3);
  nn::ThreadPool pool(2);
  const FeatureCache cache = FeatureCache::build(model.model(), recordings, wo, &pool, {});
  EXPECT_EQ(cache.windows(), 6U);
  EXPECT_GT(cache.bytes(), 0U);

  // Lane 0: recording 1 window 2; lane 1: recording 0 window 0.
  const nn::Tensor batch = cache.gather({1, 0}, {2, 0});
  ASSERT_EQ(batch.sites->batch_size(), 2);
  auto alone = [&](size_t r, uint64_t w) {
    RecordingWindowReader reader(recordings[r], wo);
    LabeledWindow lw;
    for (uint64_t k = 0; k <= w; ++k) EXPECT_TRUE(reader.next(lw));
    return model.model().backbone().forward(make_batch_input({&lw.events}, {&reader.mapping()}), nn::RunOptions{});
  };
  const nn::Tensor a = alone(1, 2);
  const nn::Tensor b = alone(0, 0);
  ASSERT_EQ(batch.sites->size(), a.sites->size() + b.sites->size());
  for (int32_t i = 0; i < batch.sites->size(); ++i) {
    const nn::Site s = batch.sites->sites()[static_cast<size_t>(i)];
    const nn::Tensor& src = s.batch == 0 ? a : b;
    const int32_t j = src.sites->find(0, s.row, s.col);
    ASSERT_GE(j, 0);
    // The cache ran both windows in chunks of their recording: the same values up to rounding.
    EXPECT_LT((batch.values.row(i) - src.values.row(j)).cwiseAbs().maxCoeff(),
              1e-5F * (1.0F + src.values.row(j).cwiseAbs().maxCoeff()))
        << "site " << i;
  }
  // A limit below the features' largest size (6 windows x 35 grid sites x 16 channels) fails
  // before any work, with the sizes and the option in the message.
  try {
    FeatureCache::build(model.model(), recordings, wo, nullptr, {}, 100);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("6 windows"), std::string::npos) << what;
    EXPECT_NE(what.find("--freeze-backbone"), std::string::npos) << what;
  }
  // Built again: the same chunks, the same bits.
  const FeatureCache again = FeatureCache::build(model.model(), recordings, wo, nullptr, {});
  EXPECT_EQ(again.gather({1, 0}, {2, 0}).values, batch.values);
  try {
    cache.gather({1}, {3});
    FAIL() << "no error";
  } catch (const std::out_of_range& e) {
    EXPECT_NE(std::string(e.what()).find("recording 1 window 3"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace evrace::train
