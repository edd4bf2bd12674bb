// A batch of lanes must be the same computation as each lane alone (eval mode: batch norm uses
// its running statistics, so the batch cannot mix lanes). Guards the batch index through every
// layer: a lane's outputs depending on another lane would pair inputs with the wrong labels.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "evrace/events/event.hpp"
#include "evrace/train/lane_model.hpp"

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
  LaneModel batched(architecture, model_preset("tiny"));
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
    LaneModel single(architecture, model_preset("tiny"));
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

// Backward in eval mode is linear in the upstream gradient and lanes do not interact, so the
// parameter gradients of a batch must equal the sum of each lane's own.
void expect_batch_gradient_is_sum_of_lanes(const std::string& architecture, const std::string& preset = "tiny") {
  const events::PlaneMapping mapping({240, 180});
  std::vector<std::vector<events::Event>> windows;
  for (uint32_t s = 0; s < 3; ++s) windows.push_back(random_window(s + 11, 800));
  nn::RunOptions run;
  run.record = true;
  const auto grads_of = [&](const std::vector<size_t>& lanes, const Eigen::MatrixXf& upstream) {
    LaneModel m(architecture, model_preset(preset));
    m.model().initialize(3);
    m.model().zero_grad();
    std::vector<const std::vector<events::Event>*> ptrs;
    std::vector<const events::PlaneMapping*> maps;
    for (size_t l : lanes) {
      ptrs.push_back(&windows[l]);
      maps.push_back(&mapping);
    }
    nn::Tensor y = m.forward(make_batch_input(ptrs, maps), std::vector<bool>(lanes.size(), true), run);
    for (size_t k = 0; k < lanes.size(); ++k) {
      y.values.row(static_cast<Eigen::Index>(k)) = upstream.row(static_cast<Eigen::Index>(lanes[k]));
    }
    m.backward({y}, run);
    std::vector<Eigen::MatrixXf> out;
    for (const nn::Parameter& p : m.model().parameters()) out.push_back(*p.grad);
    return out;
  };
  std::mt19937 rng(7);
  std::normal_distribution<float> normal(0.0F, 1.0F);
  Eigen::MatrixXf upstream(3, model_preset(preset).outputs());
  for (Eigen::Index r = 0; r < upstream.rows(); ++r)
    for (Eigen::Index c = 0; c < upstream.cols(); ++c) upstream(r, c) = normal(rng);
  const auto batch = grads_of({0, 1, 2}, upstream);
  auto sum = grads_of({0}, upstream);
  for (size_t l = 1; l < 3; ++l) {
    const auto one = grads_of({l}, upstream);
    for (size_t p = 0; p < sum.size(); ++p) sum[p] += one[p];
  }
  LaneModel names(architecture, model_preset(preset));
  const auto params = names.model().parameters();
  for (size_t p = 0; p < sum.size(); ++p) {
    const float scale = std::max(1.0F, sum[p].cwiseAbs().maxCoeff());
    EXPECT_LT((batch[p] - sum[p]).cwiseAbs().maxCoeff(), 1e-3F * scale) << architecture << " " << params[p].name;
  }
}

TEST(BatchEquivalence, GivenThreeDifferentLanes_WhenSparseVggBackpropagatesThemBatched_ThenGradientsAreTheSumOfEachLane) {
  expect_batch_gradient_is_sum_of_lanes("sparse_vgg");
}

TEST(BatchEquivalence, GivenThreeDifferentLanes_WhenRecurrentDetectorBackpropagatesThemBatched_ThenGradientsAreTheSumOfEachLane) {
  expect_batch_gradient_is_sum_of_lanes("recurrent_detector");
}

// The paper's channel counts take the vector kernels' full-width paths.
TEST(BatchEquivalence, GivenThePaperNetwork_WhenBackpropagatedBatched_ThenGradientsAreTheSumOfEachLane) {
  expect_batch_gradient_is_sum_of_lanes("sparse_vgg", "paper");
}

// head_activity (detector_model.hpp): the collapse check `evrace train` prints at the end.
void expect_head_activity_sees_a_collapse(const std::string& architecture) {
  LaneModel m(architecture, model_preset("tiny"));
  m.model().initialize(3);
  const events::PlaneMapping mapping({240, 180});
  const auto w0 = random_window(21, 800), w1 = random_window(22, 800);
  const nn::Tensor x = make_batch_input({&w0, &w1}, {&mapping, &mapping});
  if (m.recurrent()) m.forward(x, {true, true}, nn::RunOptions{});  // a state to read
  const HeadActivity healthy = head_activity(m, x);
  EXPECT_EQ(healthy.units, model_preset("tiny").hidden_features);
  EXPECT_GT(healthy.units_firing, 0) << architecture;
  for (const nn::Parameter& p : m.model().parameters()) {
    if (p.name == "head.fc1.bias") p.value->setConstant(-1e6F);
  }
  EXPECT_EQ(head_activity(m, x).units_firing, 0) << architecture;
}

TEST(HeadActivity, GivenAHealthyAndADeadHead_WhenCounted_ThenFiringUnitsAreSeenAndThenNone) {
  expect_head_activity_sees_a_collapse("sparse_vgg");
  expect_head_activity_sees_a_collapse("recurrent_detector");
}

}  // namespace
}  // namespace evrace::train
