// Submanifold and strided 3x3 convolutions against the dense reference: forward values and active
// sets, and input/weight/bias gradients against finite differences of the reference.

#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "dense_reference.hpp"
#include "evrace/nn/strided_conv3x3.hpp"
#include "evrace/nn/submanifold_conv3x3.hpp"
#include "nn_test_util.hpp"

namespace evrace::nn {
namespace {

using testing::central_difference;
using testing::expect_gradient;
using testing::expect_matches;
using testing::random_matrix;
using testing::random_sparse;
using testing::weighted_sum;
using ReferenceConv = std::function<reference::Plane(const reference::Plane&,
                                                     const reference::ConvWeight&)>;

void give_random_bias(Conv3x3& conv, Random& rng) {
  if (conv.has_bias()) conv.bias() = random_matrix(rng, 1, conv.out_channels());
}

void check_forward(Conv3x3& conv, const Tensor& x, const ReferenceConv& ref,
                   ThreadPool* pool = nullptr) {
  RunOptions run;
  run.pool = pool;
  const Tensor y = conv.forward(x, run);
  const reference::Plane want = ref(reference::from_sparse(x),
                                    reference::conv_weight(conv.weight(),
                                                           conv.has_bias() ? &conv.bias() : nullptr,
                                                           conv.in_channels()));
  expect_matches(want, y, 1e-5);
}

// Checks every `stride`-th input and weight entry (all with stride 1).
void check_gradients(Conv3x3& conv, const Tensor& x, const ReferenceConv& ref, Random& rng,
                     ThreadPool* pool = nullptr, int stride = 1) {
  RunOptions run;
  run.record = true;
  run.pool = pool;
  const Tensor y = conv.forward(x, run);
  const Tensor r = make_sparse(y.sites, random_matrix(rng, y.sites->size(), y.channels));
  conv.zero_grad();
  const Tensor grad_in = conv.backward(r, run);
  ASSERT_EQ(grad_in.sites, x.sites);

  reference::Plane in = reference::from_sparse(x);
  reference::ConvWeight w = reference::conv_weight(
      conv.weight(), conv.has_bias() ? &conv.bias() : nullptr, conv.in_channels());
  const auto loss = [&] { return weighted_sum(ref(in, w), r); };
  for (int32_t i = 0; i < x.sites->size(); ++i) {
    const Site& s = x.sites->sites()[i];
    for (int c = 0; c < x.channels; ++c) {
      if ((i * x.channels + c) % stride != 0) continue;
      const double numeric = central_difference(in.at(s.batch, c, s.row, s.col), loss);
      expect_gradient(grad_in.values(i, c), numeric, 1e-4,
                      "input site " + std::to_string(i) + " channel " + std::to_string(c));
    }
  }
  for (size_t j = 0; j < w.w.size(); j += static_cast<size_t>(stride)) {
    const double numeric = central_difference(w.w[j], loss);
    const auto row = static_cast<Eigen::Index>(j / static_cast<size_t>(conv.out_channels()));
    const auto col = static_cast<Eigen::Index>(j % static_cast<size_t>(conv.out_channels()));
    expect_gradient(conv.weight_grad()(row, col), numeric, 1e-4, "weight " + std::to_string(j));
  }
  for (size_t j = 0; j < w.bias.size(); ++j) {
    const double numeric = central_difference(w.bias[j], loss);
    expect_gradient(conv.bias_grad()(0, static_cast<Eigen::Index>(j)), numeric, 1e-4,
                    "bias " + std::to_string(j));
  }
}

TEST(SubmanifoldConv3x3, GivenRandomSparseInput_WhenForward_ThenMatchesDenseReference) {
  Random rng(11);
  const Tensor x = random_sparse(rng, 2, 9, 13, 3, 0.35);
  for (bool bias : {false, true}) {
    SubmanifoldConv3x3 conv(3, 5, bias);
    conv.initialize(rng);
    give_random_bias(conv, rng);
    check_forward(conv, x, reference::submanifold_conv3x3);
  }
}

TEST(SubmanifoldConv3x3, GivenDenseRunsOfSites_WhenForward_ThenOutputSitesEqualInputSites) {
  Random rng(12);
  const Tensor x = random_sparse(rng, 1, 6, 7, 2, 0.9);
  SubmanifoldConv3x3 conv(2, 3, false);
  conv.initialize(rng);
  const Tensor y = conv.forward(x, {});
  EXPECT_EQ(y.sites, x.sites);
  check_forward(conv, x, reference::submanifold_conv3x3);
}

TEST(SubmanifoldConv3x3, GivenRecordedForward_WhenBackward_ThenGradientsMatchFiniteDifferences) {
  Random rng(13);
  const Tensor x = random_sparse(rng, 2, 7, 8, 3, 0.4);
  SubmanifoldConv3x3 conv(3, 4, true);
  conv.initialize(rng);
  give_random_bias(conv, rng);
  check_gradients(conv, x, reference::submanifold_conv3x3, rng);
}

TEST(SubmanifoldConv3x3, GivenManySitesAndTwoThreads_WhenForwardAndBackward_ThenMatchesReference) {
  Random rng(17);
  const Tensor x = random_sparse(rng, 2, 30, 40, 3, 0.4);  // several work chunks
  ASSERT_GT(x.sites->size(), 600);
  ThreadPool pool(2);
  SubmanifoldConv3x3 conv(3, 4, true);
  conv.initialize(rng);
  give_random_bias(conv, rng);
  check_forward(conv, x, reference::submanifold_conv3x3, &pool);
  check_gradients(conv, x, reference::submanifold_conv3x3, rng, &pool, 37);
}

TEST(SubmanifoldConv3x3, GivenTwoRecordedSteps_WhenBackwardTwice_ThenWeightGradientsAccumulate) {
  Random rng(14);
  const Tensor a = random_sparse(rng, 1, 6, 6, 2, 0.5);
  const Tensor b = random_sparse(rng, 1, 6, 6, 2, 0.5);
  SubmanifoldConv3x3 conv(2, 2, true);
  conv.initialize(rng);
  RunOptions run;
  run.record = true;
  const Tensor ya = conv.forward(a, run);
  const Tensor yb = conv.forward(b, run);
  ASSERT_EQ(conv.saved_count(), 2U);
  const Tensor gb = conv.backward(zeros_like(yb), run);  // last in, first out
  EXPECT_EQ(gb.sites, b.sites);
  Tensor ones = zeros_like(ya);
  ones.values.setOnes();
  const Tensor ga = conv.backward(ones, run);
  EXPECT_EQ(ga.sites, a.sites);
  EXPECT_EQ(conv.saved_count(), 0U);
  EXPECT_FLOAT_EQ(conv.bias_grad()(0, 0), static_cast<float>(a.sites->size()));
  conv.zero_grad();
  EXPECT_EQ(conv.bias_grad()(0, 0), 0.0F);
  EXPECT_THROW(conv.backward(ones, run), std::logic_error);
}

TEST(SubmanifoldConv3x3, GivenWrongChannelCount_WhenForward_ThenErrorNamesLayerAndCounts) {
  Random rng(15);
  const Tensor x = random_sparse(rng, 1, 5, 5, 3, 0.5);
  SubmanifoldConv3x3 conv(4, 2, false, "block1.conv1");
  try {
    conv.forward(x, {});
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("block1.conv1"), std::string::npos) << what;
    EXPECT_NE(what.find("needs 4 input channels"), std::string::npos) << what;
    EXPECT_NE(what.find("3 channels"), std::string::npos) << what;
  }
}

TEST(SubmanifoldConv3x3, GivenSeed_WhenInitialized_ThenWeightsHaveSpecStddevAndZeroBias) {
  Random rng(16);
  SubmanifoldConv3x3 conv(32, 64, true);
  conv.bias().setOnes();
  conv.initialize(rng);
  const double n = static_cast<double>(conv.weight().size());
  const double mean = conv.weight().cast<double>().sum() / n;
  const double var = (conv.weight().cast<double>().array() - mean).square().sum() / n;
  EXPECT_NEAR(mean, 0.0, 0.01 * std::sqrt(2.0 / (9 * 32)) * 10);
  EXPECT_NEAR(std::sqrt(var), std::sqrt(2.0 / (9 * 32)), 0.02 * std::sqrt(2.0 / (9 * 32)));
  EXPECT_TRUE(conv.bias().isZero());
  Random again(16);
  SubmanifoldConv3x3 twin(32, 64, true);
  twin.initialize(again);
  EXPECT_EQ(twin.weight(), conv.weight());
}

TEST(StridedConv3x3, GivenRandomSparseInput_WhenForward_ThenMatchesDenseReference) {
  Random rng(21);
  for (int rows : {3, 8, 11}) {
    const Tensor x = random_sparse(rng, 2, rows, 10, 3, 0.3);
    for (bool bias : {false, true}) {
      StridedConv3x3 conv(3, 4, bias);
      conv.initialize(rng);
      give_random_bias(conv, rng);
      check_forward(conv, x, reference::strided_conv3x3);
    }
  }
}

TEST(StridedConv3x3, GivenRecordedForward_WhenBackward_ThenGradientsMatchFiniteDifferences) {
  Random rng(22);
  const Tensor x = random_sparse(rng, 2, 9, 11, 3, 0.3);
  StridedConv3x3 conv(3, 4, true);
  conv.initialize(rng);
  give_random_bias(conv, rng);
  check_gradients(conv, x, reference::strided_conv3x3, rng);
}

TEST(StridedConv3x3, GivenManySitesAndTwoThreads_WhenForwardAndBackward_ThenMatchesReference) {
  Random rng(24);
  const Tensor x = random_sparse(rng, 2, 41, 45, 3, 0.5);  // several work chunks each way
  ThreadPool pool(2);
  StridedConv3x3 conv(3, 4, true);
  conv.initialize(rng);
  give_random_bias(conv, rng);
  check_forward(conv, x, reference::strided_conv3x3, &pool);
  check_gradients(conv, x, reference::strided_conv3x3, rng, &pool, 41);
}

TEST(StridedConv3x3, GivenPlaneSmallerThanKernel_WhenForward_ThenClearError) {
  Random rng(23);
  const Tensor x = random_sparse(rng, 1, 2, 9, 1, 1.0);
  StridedConv3x3 conv(1, 1, false);
  EXPECT_THROW(conv.forward(x, {}), std::invalid_argument);
}

}  // namespace
}  // namespace evrace::nn

namespace evrace::nn {
namespace {

// Planes above the dense-index limit (4 Mi positions) build their rulebooks through the hash
// map; the small test planes above all take the dense-index path. Both must give the reference.
TEST(Conv3x3Layers, GivenPlaneAboveTheDenseIndexLimit_WhenConvolved_ThenHashPathMatchesReference) {
  Random rng(95);
  std::vector<Site> sites;
  for (int b = 0; b < 2; ++b)
    for (int r = 1500; r < 1512; ++r)
      for (int c = 700; c < 713; ++c)
        if (rng.uniform() < 0.6) sites.push_back({b, r, c});
  sites.push_back({1, 1999, 1099});
  const ActiveSetPtr set = ActiveSet::create(2000, 1100, 2, std::move(sites));
  const Tensor x = make_sparse(set, testing::random_matrix(rng, set->size(), 2));
  SubmanifoldConv3x3 subm(2, 3, true);
  StridedConv3x3 strided(2, 3, false);
  subm.initialize(rng);
  strided.initialize(rng);
  subm.bias() = testing::random_matrix(rng, 1, 3, 0.5);
  RunOptions run;
  const reference::Plane in = reference::from_sparse(x);
  expect_matches(reference::submanifold_conv3x3(in, reference::conv_weight(subm.weight(), &subm.bias(), 2)),
                 subm.forward(x, run), 1e-5);
  expect_matches(reference::strided_conv3x3(in, reference::conv_weight(strided.weight(), nullptr, 2)),
                 strided.forward(x, run), 1e-5);
}

}  // namespace
}  // namespace evrace::nn
