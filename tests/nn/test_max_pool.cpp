// Sparse max pooling 3x3/2 against the dense reference, and its gradient.

#include <gtest/gtest.h>

#include "dense_reference.hpp"
#include "evrace/nn/sparse_max_pool3x3s2.hpp"
#include "nn_test_util.hpp"

namespace evrace::nn {
namespace {

using testing::central_difference;
using testing::expect_gradient;
using testing::random_matrix;
using testing::random_sparse;
using testing::weighted_sum;

TEST(SparseMaxPool3x3s2, GivenRandomSparseInput_WhenForward_ThenMatchesDenseReference) {
  Random rng(31);
  for (int cols : {3, 10, 15}) {
    const Tensor x = random_sparse(rng, 2, 11, cols, 3, 0.3);
    SparseMaxPool3x3s2 pool;
    testing::expect_matches(reference::max_pool3x3s2(reference::from_sparse(x)),
                            pool.forward(x, {}), 0.0);
  }
}

TEST(SparseMaxPool3x3s2, GivenNegativeActiveInputs_WhenForward_ThenInactiveSitesDoNotCountAsZero) {
  const ActiveSetPtr sites = ActiveSet::create(3, 3, 1, {{0, 0, 0}, {0, 2, 2}});
  Matrix v(2, 1);
  v << -3.0F, -2.0F;
  SparseMaxPool3x3s2 pool;
  const Tensor y = pool.forward(make_sparse(sites, v), {});
  ASSERT_EQ(y.sites->size(), 1);
  EXPECT_EQ(y.values(0, 0), -2.0F);
}

TEST(SparseMaxPool3x3s2, GivenRecordedForward_WhenBackward_ThenGradientMatchesFiniteDifferences) {
  Random rng(32);
  const Tensor x = random_sparse(rng, 2, 9, 11, 2, 0.4);
  SparseMaxPool3x3s2 pool;
  RunOptions run;
  run.record = true;
  const Tensor y = pool.forward(x, run);
  const Tensor r = make_sparse(y.sites, random_matrix(rng, y.sites->size(), y.channels));
  const Tensor grad_in = pool.backward(r, run);
  reference::Plane in = reference::from_sparse(x);
  const auto loss = [&] { return weighted_sum(reference::max_pool3x3s2(in), r); };
  for (int32_t i = 0; i < x.sites->size(); ++i) {
    const Site& s = x.sites->sites()[i];
    for (int c = 0; c < x.channels; ++c) {
      expect_gradient(grad_in.values(i, c), central_difference(in.at(s.batch, c, s.row, s.col), loss),
                      1e-4, "site " + std::to_string(i));
    }
  }
}

TEST(SparseMaxPool3x3s2, GivenTiedInputs_WhenBackward_ThenFirstInOffsetOrderTakesTheGradient) {
  const ActiveSetPtr sites = ActiveSet::create(3, 3, 1, {{0, 0, 1}, {0, 1, 0}});
  Matrix v(2, 1);
  v << 1.0F, 1.0F;
  SparseMaxPool3x3s2 pool;
  RunOptions run;
  run.record = true;
  const Tensor y = pool.forward(make_sparse(sites, v), run);
  Tensor g = zeros_like(y);
  g.values.setConstant(5.0F);
  const Tensor gi = pool.backward(g, run);
  EXPECT_EQ(gi.values(0, 0), 5.0F);  // offset 1 (row 0, col 1) comes before offset 3
  EXPECT_EQ(gi.values(1, 0), 0.0F);
}

}  // namespace
}  // namespace evrace::nn
