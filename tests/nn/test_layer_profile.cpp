// LayerProfile: a profiled forward and backward name every layer of the recurrent detector (and
// the GRU) once per window, and profiling does not change a single output bit.

#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "evrace/nn/layer_profile.hpp"
#include "evrace/nn/models.hpp"
#include "nn_test_util.hpp"

namespace evrace::nn {
namespace {

ModelConfig tiny_config() { return testing::tiny_network_config(); }

bool has_entry(const LayerProfile& p, const std::string& name, int64_t calls) {
  return std::any_of(p.entries().begin(), p.entries().end(),
                     [&](const LayerProfile::Entry& e) { return e.name == name && e.calls == calls && e.ms >= 0; });
}

TEST(LayerProfile, GivenSameNameTwice_WhenAdd_ThenOneEntryWithBothCallsInFirstSeenOrder) {
  LayerProfile p;
  p.add("b", 1.0);
  p.add("a", 2.0);
  p.add("b", 0.5);
  ASSERT_EQ(p.entries().size(), 2U);
  EXPECT_EQ(p.entries()[0].name, "b");
  EXPECT_EQ(p.entries()[0].calls, 2);
  EXPECT_DOUBLE_EQ(p.entries()[0].ms, 1.5);
  EXPECT_DOUBLE_EQ(p.total_ms(), 3.5);
  p.clear();
  EXPECT_TRUE(p.entries().empty());
}

TEST(LayerProfile, GivenProfiledRecurrentSteps_WhenForwardAndBackward_ThenEveryLayerTimedAndOutputsUnchanged) {
  Random rng(3);
  const Tensor x0 = testing::random_sparse(rng, 2, 63, 95, 2, 0.05);
  const Tensor x1 = testing::random_sparse(rng, 2, 63, 95, 2, 0.08);
  RecurrentDetector plain(tiny_config());
  RecurrentDetector profiled(tiny_config());
  plain.initialize(7);
  profiled.initialize(7);
  RunOptions run;
  run.record = true;
  RunOptions run_profiled = run;
  LayerProfile profile;
  run_profiled.profile = &profile;

  RecurrentState s_plain;
  RecurrentState s_profiled;
  std::vector<Tensor> grads;
  for (const Tensor* x : {&x0, &x1}) {
    const Tensor a = plain.forward(*x, s_plain, run);
    const Tensor b = profiled.forward(*x, s_profiled, run_profiled);
    ASSERT_TRUE(a.values == b.values);
    grads.push_back(make_dense(Matrix::Constant(2, tiny_config().outputs(), 0.1F), tiny_config().outputs(), 1, 1));
  }
  const std::vector<Tensor> ga = plain.backward(grads, run);
  const std::vector<Tensor> gb = profiled.backward(grads, run_profiled);
  ASSERT_EQ(ga.size(), gb.size());
  for (size_t t = 0; t < ga.size(); ++t) EXPECT_TRUE(ga[t].values == gb[t].values) << "step " << t;

  for (const auto& layer : profiled.backbone().layers()) {
    EXPECT_TRUE(has_entry(profile, layer->name(), 2)) << layer->name();
    EXPECT_TRUE(has_entry(profile, layer->name() + " (backward)", 2)) << layer->name();
  }
  for (const auto& layer : profiled.head().layers()) EXPECT_TRUE(has_entry(profile, layer->name(), 2)) << layer->name();
  EXPECT_TRUE(has_entry(profile, "gru", 2));
  EXPECT_TRUE(has_entry(profile, "gru (backward)", 2));
  EXPECT_GT(profile.total_ms(), 0.0);
}

}  // namespace
}  // namespace evrace::nn
