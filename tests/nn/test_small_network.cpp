// A small stack of every sparse layer type (SubM conv, BN+ReLU in training mode, max pool, strided
// conv, sparse-to-dense, linear, sigmoid) end to end: forward against the chained dense
// references, and the gradient of the first layer's weights and of the input against finite
// differences through the whole chain.

#include <gtest/gtest.h>

#include <cmath>

#include "dense_reference.hpp"
#include "evrace/nn/batch_norm_relu.hpp"
#include "evrace/nn/linear.hpp"
#include "evrace/nn/sigmoid.hpp"
#include "evrace/nn/sparse_max_pool3x3s2.hpp"
#include "evrace/nn/sparse_to_dense.hpp"
#include "evrace/nn/strided_conv3x3.hpp"
#include "evrace/nn/submanifold_conv3x3.hpp"
#include "nn_test_util.hpp"

namespace evrace::nn {
namespace {

TEST(SmallNetwork, GivenStackOfAllSparseLayers_WhenTrainedStep_ThenChainGradientsMatchFiniteDifferences) {
  Random rng(91);
  const Tensor x = testing::random_sparse(rng, 2, 15, 17, 2, 0.3);
  SubmanifoldConv3x3 conv1(2, 3, false);
  BatchNormReLU bn(3);
  SparseMaxPool3x3s2 pool;
  StridedConv3x3 conv2(3, 2, true);
  SparseToDense to_dense;
  Linear fc(2 * 3 * 3, 2, true);
  Sigmoid out_act;
  conv1.initialize(rng);
  conv2.initialize(rng);
  fc.initialize(rng);
  ThreadPool threads(2);
  RunOptions run;
  run.training = true;
  run.record = true;
  run.pool = &threads;
  const Tensor y = out_act.forward(
      fc.forward(to_dense.forward(conv2.forward(pool.forward(bn.forward(conv1.forward(x, run), run), run), run), run),
                 run),
      run);
  ASSERT_EQ(y.values.rows(), 2);
  const Matrix r = testing::random_matrix(rng, 2, 2);
  const Tensor grad_x = conv1.backward(
      bn.backward(pool.backward(conv2.backward(to_dense.backward(fc.backward(out_act.backward(
                                                   make_dense(r, 2, 1, 1), run), run), run), run), run), run),
      run);

  reference::Plane in = reference::from_sparse(x);
  reference::ConvWeight w1 = reference::conv_weight(conv1.weight(), nullptr, 2);
  const reference::ConvWeight w2 = reference::conv_weight(conv2.weight(), &conv2.bias(), 3);
  std::vector<double> fc_w, fc_b;
  for (int i = 0; i < 18; ++i)
    for (int o = 0; o < 2; ++o) fc_w.push_back(fc.weight()(i, o));
  for (int o = 0; o < 2; ++o) fc_b.push_back(fc.bias()(0, o));
  const auto chain = [&] {
    std::vector<double> mean(3, 0.0), var(3, 1.0);
    const reference::Plane h = reference::strided_conv3x3(
        reference::max_pool3x3s2(reference::batch_norm_relu(reference::submanifold_conv3x3(in, w1),
                                                            {1, 1, 1}, {0, 0, 0}, mean, var, true)),
        w2);
    return reference::linear(reference::sparse_to_dense(h), fc_w, fc_b, 2);
  };
  const auto logits = chain();
  for (int b = 0; b < 2; ++b)
    for (int o = 0; o < 2; ++o)
      ASSERT_NEAR(y.values(b, o), 1.0 / (1.0 + std::exp(-logits[b][o])), 1e-5);
  const auto loss = [&] {
    const auto l = chain();
    double s = 0.0;
    for (int b = 0; b < 2; ++b)
      for (int o = 0; o < 2; ++o) s += r(b, o) / (1.0 + std::exp(-l[b][o]));
    return s;
  };
  for (int32_t i = 0; i < x.sites->size(); i += 5) {
    const Site& s = x.sites->sites()[i];
    for (int c = 0; c < 2; ++c)
      testing::expect_gradient(grad_x.values(i, c),
                               testing::central_difference(in.at(s.batch, c, s.row, s.col), loss), 1e-3,
                               "input site " + std::to_string(i));
  }
  for (size_t j = 0; j < w1.w.size(); j += 2) {
    testing::expect_gradient(conv1.weight_grad()(static_cast<Eigen::Index>(j / 3), static_cast<Eigen::Index>(j % 3)),
                             testing::central_difference(w1.w[j], loss), 1e-3, "conv1 weight " + std::to_string(j));
  }
}

}  // namespace
}  // namespace evrace::nn
