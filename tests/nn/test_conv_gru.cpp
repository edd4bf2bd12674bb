// ConvGRU against a dense double reference built from the reference submanifold convolution:
// union active set, forward values, one-step and three-step (BPTT) gradients, orthogonal init.

#include <gtest/gtest.h>

#include <cmath>

#include "dense_reference.hpp"
#include "evrace/nn/conv_gru.hpp"
#include "nn_test_util.hpp"

namespace evrace::nn {
namespace {

using testing::central_difference;
using testing::expect_gradient;
using testing::random_matrix;
using testing::random_sparse;

using reference::GruWeights;

GruWeights weights_of(ConvGRU& gru, int in_channels) {
  return {reference::conv_weight(gru.update_gate().weight(), &gru.update_gate().bias(), in_channels),
          reference::conv_weight(gru.reset_gate().weight(), &gru.reset_gate().bias(), in_channels),
          reference::conv_weight(gru.candidate().weight(), &gru.candidate().bias(), in_channels)};
}

// SPEC.md section 3 written out densely over the union mask (dense_reference.cpp).
reference::Plane reference_gru(const reference::Plane& x, const reference::Plane& h, const GruWeights& w) {
  return reference::conv_gru(x, h, w);
}

void randomise_biases(ConvGRU& gru, Random& rng, int hidden) {
  gru.update_gate().bias() = random_matrix(rng, 1, hidden, 0.5);
  gru.reset_gate().bias() = random_matrix(rng, 1, hidden, 0.5);
  gru.candidate().bias() = random_matrix(rng, 1, hidden, 0.5);
}

TEST(ConvGRU, GivenInputAndStateWithDifferentSites_WhenStep_ThenUnionSetAndReferenceValues) {
  Random rng(81);
  const Tensor x = random_sparse(rng, 2, 5, 7, 3, 0.4);
  const Tensor h = random_sparse(rng, 2, 5, 7, 4, 0.4);
  ConvGRU gru(3, 4);
  gru.initialize(rng);
  randomise_biases(gru, rng, 4);
  const Tensor h_new = gru.step(x, h, {});
  EXPECT_EQ(h_new.sites->sites(), union_of(x.sites, h.sites)->sites());
  testing::expect_matches(
      reference_gru(reference::from_sparse(x), reference::from_sparse(h), weights_of(gru, 7)),
      h_new, 1e-5);
}

TEST(ConvGRU, GivenZeroState_WhenStep_ThenStateTakesTheInputSites) {
  Random rng(82);
  const Tensor x = random_sparse(rng, 1, 5, 5, 2, 0.5);
  ConvGRU gru(2, 3);
  gru.initialize(rng);
  const Tensor h0 = gru.zero_state(x);
  EXPECT_EQ(h0.sites->size(), 0);
  const Tensor h1 = gru.step(x, h0, {});
  EXPECT_EQ(h1.sites->sites(), x.sites->sites());
}

TEST(ConvGRU, GivenThreeRecordedSteps_WhenBackpropagatedThroughTime_ThenGradientsMatchFiniteDifferences) {
  Random rng(83);
  std::vector<Tensor> xs;
  for (int t = 0; t < 3; ++t) xs.push_back(random_sparse(rng, 1, 5, 6, 2, 0.35));
  const Tensor h0 = random_sparse(rng, 1, 5, 6, 3, 0.3);
  ConvGRU gru(2, 3);
  gru.initialize(rng);
  randomise_biases(gru, rng, 3);
  RunOptions run;
  run.record = true;
  Tensor h = h0;
  for (const Tensor& x : xs) h = gru.step(x, h, run);
  const Tensor r = make_sparse(h.sites, random_matrix(rng, h.sites->size(), 3));
  gru.zero_grad();
  Tensor grad_h = r;
  std::vector<Tensor> grad_x(3);
  for (int t = 2; t >= 0; --t) {
    ConvGRU::Gradients g = gru.backward(grad_h, run);
    grad_x[t] = g.x;
    grad_h = g.h;
  }
  EXPECT_EQ(gru.saved_count(), 0U);
  EXPECT_EQ(gru.update_gate().saved_count(), 0U);

  std::vector<reference::Plane> xp;
  for (const Tensor& x : xs) xp.push_back(reference::from_sparse(x));
  reference::Plane hp = reference::from_sparse(h0);
  GruWeights w = weights_of(gru, 5);
  const auto loss = [&] {
    reference::Plane state = hp;
    for (const reference::Plane& x : xp) state = reference_gru(x, state, w);
    return testing::weighted_sum(state, r);
  };
  for (int t = 0; t < 3; ++t) {
    for (int32_t i = 0; i < xs[t].sites->size(); ++i) {
      const Site& s = xs[t].sites->sites()[i];
      for (int c = 0; c < 2; ++c)
        expect_gradient(grad_x[t].values(i, c), central_difference(xp[t].at(s.batch, c, s.row, s.col), loss),
                        1e-3, "x step " + std::to_string(t));
    }
  }
  for (int32_t i = 0; i < h0.sites->size(); ++i) {
    const Site& s = h0.sites->sites()[i];
    for (int c = 0; c < 3; ++c)
      expect_gradient(grad_h.values(i, c), central_difference(hp.at(s.batch, c, s.row, s.col), loss),
                      1e-3, "h0");
  }
  const struct {
    SubmanifoldConv3x3* conv;
    reference::ConvWeight* w;
  } gates[] = {{&gru.update_gate(), &w.z}, {&gru.reset_gate(), &w.r}, {&gru.candidate(), &w.c}};
  for (const auto& gate : gates) {
    for (size_t j = 0; j < gate.w->w.size(); j += 3) {
      expect_gradient(gate.conv->weight_grad()(static_cast<Eigen::Index>(j / 3), static_cast<Eigen::Index>(j % 3)),
                      central_difference(gate.w->w[j], loss), 1e-3, gate.conv->name() + " weight");
    }
    for (size_t j = 0; j < 3; ++j) {
      expect_gradient(gate.conv->bias_grad()(0, static_cast<Eigen::Index>(j)),
                      central_difference(gate.w->bias[j], loss), 1e-3, gate.conv->name() + " bias");
    }
  }
}

TEST(ConvGRU, GivenSeed_WhenInitialized_ThenGateWeightsAreOrthogonalAndBiasesZero) {
  Random rng(84);
  ConvGRU gru(6, 8);  // 9 * 14 = 126 > 8: rows orthonormal
  gru.update_gate().bias().setOnes();
  gru.initialize(rng);
  Eigen::MatrixXd flat(8, 126);
  const Matrix& w = gru.update_gate().weight();
  for (int o = 0; o < 8; ++o)
    for (int i = 0; i < 14; ++i)
      for (int k = 0; k < 9; ++k) flat(o, i * 9 + k) = w(k * 14 + i, o);
  EXPECT_TRUE((flat * flat.transpose()).isApprox(Eigen::MatrixXd::Identity(8, 8), 1e-5));
  EXPECT_TRUE(gru.update_gate().bias().isZero());
  EXPECT_NE(gru.update_gate().weight(), gru.reset_gate().weight());

  Matrix tall = Matrix::Zero(9 * 1, 20);  // 20 > 9: columns orthonormal
  fill_orthogonal_conv_weight(tall, 1, rng);
  const Eigen::MatrixXd t = tall.cast<double>();
  EXPECT_TRUE((t * t.transpose()).isApprox(Eigen::MatrixXd::Identity(9, 9), 1e-5));
}

TEST(ConvGRU, GivenPaperSizes_WhenCountingParameters_ThenTheGruShareOfThePaperModel) {
  ConvGRU gru(256, 256);
  size_t n = 0;
  for (const Parameter& p : gru.parameters()) n += static_cast<size_t>(p.value->size());
  EXPECT_EQ(n, 14880353U - 11340641U);  // recurrent minus non-recurrent model (SPEC.md section 3)
}

}  // namespace
}  // namespace evrace::nn
