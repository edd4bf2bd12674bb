// Dense baseline layers (dense conv same / stride 2, dense max pool, dense BN+ReLU, dense to
// sparse) against the double references and finite differences.

#include <gtest/gtest.h>

#include <cmath>

#include "dense_reference.hpp"
#include "evrace/nn/dense_batch_norm_relu.hpp"
#include "evrace/nn/dense_conv3x3.hpp"
#include "evrace/nn/dense_max_pool3x3s2.hpp"
#include "evrace/nn/dense_to_sparse.hpp"
#include "evrace/nn/submanifold_conv3x3.hpp"
#include "nn_test_util.hpp"

namespace evrace::nn {
namespace {

using testing::central_difference;
using testing::expect_gradient;
using testing::random_matrix;

Tensor random_dense(Random& rng, int batch, int channels, int rows, int cols) {
  return make_dense(random_matrix(rng, batch, int64_t{channels} * rows * cols), channels, rows, cols);
}

void expect_dense_matches(const reference::Plane& want, const Tensor& got, double tol) {
  ASSERT_FALSE(got.is_sparse());
  ASSERT_EQ(got.channels, want.channels);
  ASSERT_EQ(got.rows, want.rows);
  ASSERT_EQ(got.cols, want.cols);
  ASSERT_EQ(got.values.rows(), want.batch);
  const reference::Plane g = reference::from_dense(got);
  for (size_t i = 0; i < g.values.size(); ++i)
    ASSERT_NEAR(g.values[i], want.values[i], tol * (1.0 + std::abs(want.values[i]))) << "value " << i;
}

// sum of r . plane over the dense layout of r.
double weighted(const reference::Plane& p, const Matrix& r) {
  double s = 0.0;
  for (int b = 0; b < p.batch; ++b)
    for (int c = 0; c < p.channels; ++c)
      for (int y = 0; y < p.rows; ++y)
        for (int x = 0; x < p.cols; ++x) s += r(b, (int64_t{c} * p.rows + y) * p.cols + x) * p.at(b, c, y, x);
  return s;
}

void check_conv(DenseConvGeometry geometry, int rows, int cols, uint64_t seed) {
  Random rng(seed);
  DenseConv3x3 conv(3, 4, true, geometry);
  conv.initialize(rng);
  conv.bias() = random_matrix(rng, 1, 4, 0.5);
  const Tensor x = random_dense(rng, 2, 3, rows, cols);
  RunOptions run;
  run.record = true;
  const Tensor y = conv.forward(x, run);
  const int stride = geometry == DenseConvGeometry::kSame ? 1 : 2;
  const int pad = geometry == DenseConvGeometry::kSame ? 1 : 0;
  reference::Plane in = reference::from_dense(x);
  reference::ConvWeight w = reference::conv_weight(conv.weight(), &conv.bias(), 3);
  expect_dense_matches(reference::dense_conv3x3(in, w, stride, pad), y, 1e-5);
  const Matrix r = random_matrix(rng, y.values.rows(), y.values.cols());
  const Tensor gx = conv.backward(make_dense(r, y.channels, y.rows, y.cols), run);
  const auto loss = [&] { return weighted(reference::dense_conv3x3(in, w, stride, pad), r); };
  for (Eigen::Index j = 0; j < x.values.cols(); j += 7) {
    const int c = static_cast<int>(j / (rows * cols)), p = static_cast<int>(j % (rows * cols));
    expect_gradient(gx.values(1, j), central_difference(in.at(1, c, p / cols, p % cols), loss), 1e-3,
                    "input " + std::to_string(j));
  }
  for (size_t j = 0; j < w.w.size(); j += 5)
    expect_gradient(conv.weight_grad()(static_cast<Eigen::Index>(j / 4), static_cast<Eigen::Index>(j % 4)),
                    central_difference(w.w[j], loss), 1e-3, "weight " + std::to_string(j));
  for (int o = 0; o < 4; ++o)
    expect_gradient(conv.bias_grad()(0, o), central_difference(w.bias[o], loss), 1e-3, "bias");
}

TEST(DenseConv3x3, GivenSameGeometry_WhenForwardAndBackward_ThenMatchesReferenceAndFiniteDifferences) {
  check_conv(DenseConvGeometry::kSame, 6, 7, 201);
}

TEST(DenseConv3x3, GivenStride2Geometry_WhenForwardAndBackward_ThenMatchesReferenceAndFiniteDifferences) {
  check_conv(DenseConvGeometry::kStride2, 9, 8, 202);
}

TEST(DenseConv3x3, GivenFullyActivePlane_WhenComparedWithSubmanifoldConv_ThenSameValues) {
  Random rng(203);
  DenseConv3x3 dense(2, 3, false, DenseConvGeometry::kSame);
  SubmanifoldConv3x3 sparse(2, 3, false);
  sparse.initialize(rng);
  dense.weight() = sparse.weight();
  const Tensor s = testing::random_sparse(rng, 1, 5, 6, 2, 1.1);  // density > 1: every site
  ASSERT_EQ(s.sites->size(), 30);
  RunOptions run;
  Matrix dense_in(1, 60);
  for (int32_t i = 0; i < 30; ++i)
    for (int c = 0; c < 2; ++c) dense_in(0, c * 30 + i) = s.values(i, c);
  const Tensor yd = dense.forward(make_dense(dense_in, 2, 5, 6), run);
  const Tensor ys = sparse.forward(s, run);
  for (int32_t i = 0; i < 30; ++i)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(yd.values(0, c * 30 + i), ys.values(i, c), 1e-5);
}

TEST(DenseConv3x3, GivenBatchOnThreads_WhenForwardAndBackward_ThenBitIdenticalToSerial) {
  Random rng(204);
  DenseConv3x3 a(3, 5, true, DenseConvGeometry::kSame), b(3, 5, true, DenseConvGeometry::kSame);
  a.initialize(rng);
  b.weight() = a.weight();
  const Tensor x = random_dense(rng, 4, 3, 8, 9);
  ThreadPool pool(3);
  RunOptions serial, threaded;
  serial.record = threaded.record = true;
  threaded.pool = &pool;
  const Tensor ya = a.forward(x, serial), yb = b.forward(x, threaded);
  EXPECT_EQ(ya.values, yb.values);
  const Matrix r = random_matrix(rng, ya.values.rows(), ya.values.cols());
  const Tensor ga = a.backward(make_dense(r, 5, 8, 9), serial), gb = b.backward(make_dense(r, 5, 8, 9), threaded);
  EXPECT_EQ(ga.values, gb.values);
  EXPECT_EQ(a.weight_grad(), b.weight_grad());
  EXPECT_EQ(a.bias_grad(), b.bias_grad());
}

TEST(DenseConv3x3, GivenWrongInput_WhenForward_ThenErrorNamesLayerAndShape) {
  DenseConv3x3 conv(3, 4, false, DenseConvGeometry::kStride2, "reduce.conv");
  Random rng(205);
  RunOptions run;
  try {
    conv.forward(random_dense(rng, 1, 2, 5, 5), run);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("reduce.conv"), std::string::npos) << e.what();
  }
  EXPECT_THROW(conv.forward(random_dense(rng, 1, 3, 2, 5), run), std::invalid_argument);
}

TEST(DenseMaxPool3x3s2, GivenDenseMap_WhenForwardAndBackward_ThenMaxOfWindowAndGradientToArgmax) {
  Random rng(206);
  DenseMaxPool3x3s2 pool;
  const Tensor x = random_dense(rng, 2, 3, 9, 7);
  RunOptions run;
  run.record = true;
  const Tensor y = pool.forward(x, run);
  reference::Plane in = reference::from_dense(x);
  expect_dense_matches(reference::dense_max_pool3x3s2(in), y, 0.0);
  const Matrix r = random_matrix(rng, y.values.rows(), y.values.cols());
  const Tensor g = pool.backward(make_dense(r, 3, y.rows, y.cols), run);
  const auto loss = [&] { return weighted(reference::dense_max_pool3x3s2(in), r); };
  for (Eigen::Index j = 0; j < x.values.cols(); ++j) {
    const int c = static_cast<int>(j / 63), p = static_cast<int>(j % 63);
    expect_gradient(g.values(0, j), central_difference(in.at(0, c, p / 7, p % 7), loss), 1e-4,
                    "input " + std::to_string(j));
  }
}

TEST(DenseMaxPool3x3s2, GivenTiedWindow_WhenBackward_ThenOnlyTheFirstOffsetGetsTheGradient) {
  DenseMaxPool3x3s2 pool;
  RunOptions run;
  run.record = true;
  const Tensor y = pool.forward(make_dense(Matrix::Ones(1, 9), 1, 3, 3), run);
  ASSERT_EQ(y.values.size(), 1);
  const Tensor g = pool.backward(make_dense(Matrix::Constant(1, 1, 2.0F), 1, 1, 1), run);
  EXPECT_EQ(g.values(0, 0), 2.0F);
  EXPECT_EQ(g.values.sum(), 2.0F);
}

TEST(DenseBatchNormReLU, GivenTrainingMode_WhenForwardAndBackward_ThenStatsOverAllPositionsAndFiniteDifferences) {
  Random rng(207);
  DenseBatchNormReLU bn(3);
  bn.inner().gamma() = random_matrix(rng, 1, 3, 0.5).array() + 1.0F;
  bn.inner().beta() = random_matrix(rng, 1, 3, 0.3);
  const Tensor x = random_dense(rng, 2, 3, 4, 5);
  RunOptions run;
  run.training = run.record = true;
  const Tensor y = bn.forward(x, run);
  reference::Plane in = reference::from_dense(x);
  std::vector<double> gamma, beta, mean(3, 0.0), var(3, 1.0);
  for (int c = 0; c < 3; ++c) {
    gamma.push_back(bn.inner().gamma()(0, c));
    beta.push_back(bn.inner().beta()(0, c));
  }
  expect_dense_matches(reference::batch_norm_relu(in, gamma, beta, mean, var, true), y, 1e-5);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(bn.inner().running_mean()(0, c), mean[c], 1e-6);
    EXPECT_NEAR(bn.inner().running_var()(0, c), var[c], 1e-6);
  }
  const Matrix r = random_matrix(rng, 2, 60);
  const Tensor g = bn.backward(make_dense(r, 3, 4, 5), run);
  const auto loss = [&] {
    std::vector<double> m(3, 0.0), v(3, 1.0);
    return weighted(reference::batch_norm_relu(in, gamma, beta, m, v, true), r);
  };
  for (Eigen::Index j = 0; j < 60; j += 3) {
    const int c = static_cast<int>(j / 20), p = static_cast<int>(j % 20);
    expect_gradient(g.values(1, j), central_difference(in.at(1, c, p / 5, p % 5), loss), 1e-3,
                    "input " + std::to_string(j));
  }
}

TEST(DenseToSparse, GivenMapWithZeroPositions_WhenForward_ThenActiveIffAnyChannelNonZeroAndBackwardScatters) {
  Matrix v = Matrix::Zero(2, 2 * 3 * 4);
  v(0, 0 * 12 + 5) = 1.5F;   // sample 0, channel 0, (1, 1)
  v(0, 1 * 12 + 5) = -2.0F;  // same site, channel 1
  v(1, 1 * 12 + 11) = 3.0F;  // sample 1, channel 1 only, (2, 3)
  DenseToSparse to_sparse;
  RunOptions run;
  run.record = true;
  const Tensor s = to_sparse.forward(make_dense(v, 2, 3, 4), run);
  ASSERT_EQ(s.sites->size(), 2);
  EXPECT_EQ(s.sites->sites()[0], (Site{0, 1, 1}));
  EXPECT_EQ(s.sites->sites()[1], (Site{1, 2, 3}));
  EXPECT_EQ(s.values(0, 0), 1.5F);
  EXPECT_EQ(s.values(0, 1), -2.0F);
  EXPECT_EQ(s.values(1, 0), 0.0F);
  EXPECT_EQ(s.values(1, 1), 3.0F);
  Matrix gs(2, 2);
  gs << 1, 2, 3, 4;
  const Tensor g = to_sparse.backward(make_sparse(s.sites, gs), run);
  EXPECT_EQ(g.values(0, 5), 1.0F);
  EXPECT_EQ(g.values(0, 12 + 5), 2.0F);
  EXPECT_EQ(g.values(1, 11), 3.0F);
  EXPECT_EQ(g.values(1, 12 + 11), 4.0F);
  EXPECT_EQ(g.values.sum(), 10.0F);
}

}  // namespace
}  // namespace evrace::nn
