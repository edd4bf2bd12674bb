// Recycling the head's dormant hidden units (dormant_units.hpp): which units count as dormant,
// what a recycle changes (and what it leaves bit for bit), Adam's moments, determinism, restore.
#include <gtest/gtest.h>

#include "evrace/nn/adam.hpp"
#include "evrace/nn/random.hpp"
#include "evrace/train/lane_model.hpp"
#include "evrace/train/dormant_units.hpp"

namespace evrace::train {
namespace {

std::vector<events::Event> window_of(uint64_t seed) {
  nn::Random rng(seed);
  std::vector<events::Event> w;
  for (int i = 0; i < 400; ++i) {
    w.push_back({i * 1000, static_cast<uint16_t>(rng.uniform() * 240), static_cast<uint16_t>(rng.uniform() * 180),
                 static_cast<uint8_t>(rng.uniform() < 0.5 ? 1 : 0)});
  }
  return w;
}

nn::Parameter parameter(LaneModel& m, const std::string& name) {
  for (const nn::Parameter& p : m.model().parameters()) {
    if (p.name == name) return p;
  }
  throw std::runtime_error("no parameter " + name);
}

struct DormantFixture : ::testing::Test {
  DormantFixture() : model("recurrent_detector", model_preset("tiny")), mapping({240, 180}) {
    model.model().initialize(3);
    // Units 5 and 9 can never fire: their pre-activation is far below zero for any input.
    nn::Matrix& bias = *parameter(model, "head.fc1.bias").value;
    bias(0, 5) = -1e6F;
    bias(0, 9) = -1e6F;
    w1 = parameter(model, "head.fc1.weight");
    b1 = parameter(model, "head.fc1.bias");
    w2 = parameter(model, "head.fc2.weight");
  }
  nn::Tensor input(uint64_t seed) {
    windows = {window_of(seed), window_of(seed + 1)};
    return make_batch_input({&windows[0], &windows[1]}, {&mapping, &mapping});
  }
  // One recorded step (two lanes), as the trainer runs it; returns the output.
  nn::Matrix recorded_step(uint64_t seed) {
    const nn::RunOptions run{true, true, nullptr};
    return model.forward(input(seed), {true, true}, run).values;
  }

  LaneModel model;
  events::PlaneMapping mapping;
  std::vector<std::vector<events::Event>> windows;
  nn::Parameter w1, b1, w2;
};

TEST_F(DormantFixture, GivenUnitsThatNeverFire_WhenRecycled_ThenOnlyTheyGetNewInAndZeroOutWeights) {
  DormantUnitRecycler recycler(model);
  ASSERT_EQ(recycler.units(), 64);
  const nn::Matrix y_before = recorded_step(11);
  recycler.observe_last_step();
  recorded_step(12);
  recycler.observe_last_step();
  EXPECT_EQ(recycler.windows_observed(), 4);
  const std::vector<int64_t> fired = recycler.fired();
  EXPECT_EQ(fired[5], 0);
  EXPECT_EQ(fired[9], 0);
  int64_t dormant = 0;
  for (int64_t f : fired) dormant += f == 0 ? 1 : 0;
  ASSERT_LT(dormant, 64);

  const nn::Matrix w1_before = *w1.value, b1_before = *b1.value, w2_before = *w2.value;
  nn::Adam adam(model.model().parameters());
  EXPECT_EQ(recycler.recycle(adam, 77), dormant);
  EXPECT_EQ(recycler.windows_observed(), 0);
  for (Eigen::Index k = 0; k < 64; ++k) {
    if (fired[static_cast<size_t>(k)] == 0) {
      EXPECT_NE(w1.value->col(k), w1_before.col(k)) << k;
      EXPECT_EQ((*b1.value)(0, k), 0.0F) << k;
      EXPECT_TRUE(w2.value->row(k).isZero()) << k;
    } else {
      EXPECT_EQ(w1.value->col(k), w1_before.col(k)) << k;
      EXPECT_EQ((*b1.value)(0, k), b1_before(0, k)) << k;
      EXPECT_EQ(w2.value->row(k), w2_before.row(k)) << k;
    }
  }
  // On an observed window the recycled units contributed nothing, and their outgoing weights are
  // zero now: the same outputs (training mode, batch statistics, a fresh state).
  EXPECT_EQ(recorded_step(11), y_before);
}

TEST_F(DormantFixture, GivenAdamMoments_WhenUnitsAreRecycled_ThenOnlyTheirEntriesRestartFromZero) {
  nn::Adam adam(model.model().parameters());
  auto constant_gradient_step = [&] {
    for (const nn::Parameter& p : model.model().parameters()) p.grad->setConstant(0.5F);
    adam.step();
  };
  constant_gradient_step();
  DormantUnitRecycler recycler(model);
  recorded_step(22);
  recycler.observe_last_step();
  Eigen::Index kept = 0;
  while (recycler.fired()[static_cast<size_t>(kept)] == 0) ++kept;
  ASSERT_GE(recycler.recycle(adam, 5), 2);
  const nn::Matrix w2_before = *w2.value;
  constant_gradient_step();
  // Second step, same gradient: kept entries move by the full rate (m^ = g, v^ = g^2); recycled
  // ones, their moments restarted at step 2, by (0.1 / 0.19) / sqrt(0.001 / 0.001999) of it.
  const double lr = adam.options().learning_rate;
  EXPECT_NEAR((*w2.value)(5, 0) - w2_before(5, 0), -lr * 0.7441368, 1e-9);
  EXPECT_NEAR((*w2.value)(kept, 0) - w2_before(kept, 0), -lr, 2e-8);
  EXPECT_GE(adam.parameter_index("head.fc2.weight"), 0);
  EXPECT_EQ(adam.parameter_index("no.such"), -1);
  EXPECT_THROW(adam.reset_moments(0, 0, 0, 1000000, 1), std::out_of_range);
  EXPECT_THROW(adam.reset_moments(-1, 0, 0, 1, 1), std::out_of_range);
}

TEST_F(DormantFixture, GivenTheSameSeed_WhenRecycledTwice_ThenTheSameWeightsAndAnotherSeedOthers) {
  std::vector<nn::Matrix> start;
  for (const nn::Parameter& p : model.model().parameters()) start.push_back(*p.value);
  auto recycle_with = [&](uint64_t seed) {
    size_t i = 0;
    for (const nn::Parameter& p : model.model().parameters()) *p.value = start[i++];
    DormantUnitRecycler recycler(model);
    recorded_step(31);
    recycler.observe_last_step();
    nn::Adam adam(model.model().parameters());
    recycler.recycle(adam, seed);
    for (const auto& layer : model.model().head().layers()) layer->clear_saved();
    return nn::Matrix(*w1.value);
  };
  const nn::Matrix a = recycle_with(1), b = recycle_with(1), c = recycle_with(2);
  EXPECT_EQ(a, b);
  EXPECT_NE(a.col(5), c.col(5));
}

TEST_F(DormantFixture, GivenNoRecordedStep_WhenObserved_ThenALogicErrorAndBadRestoresAreRefused) {
  DormantUnitRecycler recycler(model);
  EXPECT_THROW(recycler.observe_last_step(), std::logic_error);
  EXPECT_THROW(recycler.restore(std::vector<int64_t>(3, 0), 10), std::invalid_argument);
  EXPECT_THROW(recycler.restore(std::vector<int64_t>(64, 11), 10), std::invalid_argument);
  recycler.restore(std::vector<int64_t>(64, 10), 10);
  EXPECT_EQ(recycler.windows_observed(), 10);
}

}  // namespace
}  // namespace evrace::train
