// Sparse-to-dense, linear and the elementwise activations against reference loops and finite
// differences.

#include <gtest/gtest.h>

#include <cmath>

#include "dense_reference.hpp"
#include "evrace/nn/linear.hpp"
#include "evrace/nn/relu.hpp"
#include "evrace/nn/sigmoid.hpp"
#include "evrace/nn/sparse_to_dense.hpp"
#include "evrace/nn/tanh.hpp"
#include "nn_test_util.hpp"

namespace evrace::nn {
namespace {

using testing::central_difference;
using testing::expect_gradient;
using testing::random_matrix;
using testing::random_sparse;

TEST(SparseToDense, GivenSparseInput_WhenForward_ThenChannelMajorPlaneWithZerosAtInactiveSites) {
  Random rng(51);
  const Tensor x = random_sparse(rng, 3, 5, 7, 4, 0.3);
  SparseToDense to_dense;
  RunOptions run;
  run.record = true;
  const Tensor y = to_dense.forward(x, run);
  ASSERT_FALSE(y.is_sparse());
  const auto want = reference::sparse_to_dense(reference::from_sparse(x));
  ASSERT_EQ(y.values.rows(), 3);
  ASSERT_EQ(y.values.cols(), 4 * 5 * 7);
  for (int b = 0; b < 3; ++b)
    for (Eigen::Index j = 0; j < y.values.cols(); ++j) ASSERT_EQ(y.values(b, j), want[b][j]);
  // Backward is the gather at the active sites: the gradient of sum(R . y) is R there.
  const Matrix r = random_matrix(rng, 3, y.values.cols());
  const Tensor g = to_dense.backward(make_dense(r, 4, 5, 7), run);
  for (int32_t i = 0; i < x.sites->size(); ++i) {
    const Site& s = x.sites->sites()[i];
    for (int c = 0; c < 4; ++c) EXPECT_EQ(g.values(i, c), r(s.batch, c * 35 + s.row * 7 + s.col));
  }
}

TEST(Linear, GivenDenseInput_WhenForwardAndBackward_ThenMatchesReferenceAndFiniteDifferences) {
  Random rng(52);
  Linear fc(6, 4, true);
  fc.initialize(rng);
  fc.bias() = random_matrix(rng, 1, 4);
  const Matrix x = random_matrix(rng, 3, 6);
  RunOptions run;
  run.record = true;
  const Tensor y = fc.forward(make_dense(x, 6, 1, 1), run);
  std::vector<std::vector<double>> xs(3, std::vector<double>(6));
  for (int b = 0; b < 3; ++b)
    for (int i = 0; i < 6; ++i) xs[b][i] = x(b, i);
  std::vector<double> w, bias;
  for (int i = 0; i < 6; ++i)
    for (int o = 0; o < 4; ++o) w.push_back(fc.weight()(i, o));
  for (int o = 0; o < 4; ++o) bias.push_back(fc.bias()(0, o));
  const auto want = reference::linear(xs, w, bias, 4);
  for (int b = 0; b < 3; ++b)
    for (int o = 0; o < 4; ++o) ASSERT_NEAR(y.values(b, o), want[b][o], 1e-5);

  const Matrix r = random_matrix(rng, 3, 4);
  const Tensor g = fc.backward(make_dense(r, 4, 1, 1), run);
  const auto loss = [&] {
    const auto out = reference::linear(xs, w, bias, 4);
    double s = 0.0;
    for (int b = 0; b < 3; ++b)
      for (int o = 0; o < 4; ++o) s += r(b, o) * out[b][o];
    return s;
  };
  for (int b = 0; b < 3; ++b)
    for (int i = 0; i < 6; ++i)
      expect_gradient(g.values(b, i), central_difference(xs[b][i], loss), 1e-4, "input");
  for (int i = 0; i < 6; ++i)
    for (int o = 0; o < 4; ++o)
      expect_gradient(fc.weight_grad()(i, o), central_difference(w[i * 4 + o], loss), 1e-4, "weight");
  for (int o = 0; o < 4; ++o)
    expect_gradient(fc.bias_grad()(0, o), central_difference(bias[o], loss), 1e-4, "bias");
}

TEST(Linear, GivenWrongFeatureCount_WhenForward_ThenErrorNamesExpectedCount) {
  Linear fc(8960, 1024, true, "head.fc1");
  Matrix x = Matrix::Zero(1, 100);
  try {
    fc.forward(make_dense(x, 100, 1, 1), {});
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("head.fc1: needs 8960 features"), std::string::npos)
        << e.what();
  }
}

// Checks forward against f and backward against finite differences of f, on a sparse tensor.
void check_activation(Layer& layer, double (*f)(double)) {
  Random rng(53);
  const Tensor x = random_sparse(rng, 2, 5, 6, 3, 0.5);
  RunOptions run;
  run.record = true;
  const Tensor y = layer.forward(x, run);
  ASSERT_EQ(y.sites, x.sites);
  const Matrix r = random_matrix(rng, x.values.rows(), x.values.cols());
  const Tensor g = layer.backward(make_sparse(x.sites, r), run);
  for (Eigen::Index i = 0; i < x.values.rows(); ++i) {
    for (Eigen::Index c = 0; c < x.values.cols(); ++c) {
      double v = x.values(i, c);
      ASSERT_NEAR(y.values(i, c), f(v), 1e-6);
      const double numeric = r(i, c) * central_difference(v, [&] { return f(v); });
      expect_gradient(g.values(i, c), numeric, 1e-4, layer.name());
    }
  }
}

TEST(Activations, GivenSparseInput_WhenForwardAndBackward_ThenMatchFunctionAndFiniteDifferences) {
  ReLU relu;
  check_activation(relu, [](double v) { return v > 0.0 ? v : 0.0; });
  Sigmoid sigmoid;
  check_activation(sigmoid, [](double v) { return 1.0 / (1.0 + std::exp(-v)); });
  Tanh tanh_layer;
  check_activation(tanh_layer, [](double v) { return std::tanh(v); });
}

TEST(Activations, GivenDenseInput_WhenForward_ThenLayoutIsKept) {
  Sigmoid sigmoid;
  Matrix x = Matrix::Zero(2, 3);
  const Tensor y = sigmoid.forward(make_dense(x, 3, 1, 1), {});
  EXPECT_FALSE(y.is_sparse());
  EXPECT_EQ(y.values(1, 2), 0.5F);
}

}  // namespace
}  // namespace evrace::nn
