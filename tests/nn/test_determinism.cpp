// Same input, seed and thread count give bit-identical outputs; the kernels' fixed partitioning
// also makes them identical across thread counts.

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

#include "evrace/nn/batch_norm_relu.hpp"
#include "evrace/nn/sparse_max_pool3x3s2.hpp"
#include "evrace/nn/strided_conv3x3.hpp"
#include "evrace/nn/submanifold_conv3x3.hpp"
#include "nn_test_util.hpp"

namespace evrace::nn {
namespace {

struct Result {
  Matrix out, grad_in, grad_w1, grad_w2, grad_w3;
};

// A small stack large enough that every kernel splits into several tasks.
Result run_stack(int threads) {
  Random rng(71);
  const Tensor x = testing::random_sparse(rng, 2, 60, 80, 4, 0.25);
  SubmanifoldConv3x3 c1(4, 16, false);
  BatchNormReLU bn(16);
  SparseMaxPool3x3s2 pool;
  SubmanifoldConv3x3 c2(16, 8, true);
  StridedConv3x3 c3(8, 8, false);
  c1.initialize(rng);
  c2.initialize(rng);
  c3.initialize(rng);
  std::unique_ptr<ThreadPool> tp = threads > 1 ? std::make_unique<ThreadPool>(threads) : nullptr;
  RunOptions run;
  run.training = true;
  run.record = true;
  run.pool = tp.get();
  const Tensor y = c3.forward(c2.forward(pool.forward(bn.forward(c1.forward(x, run), run), run), run), run);
  const Tensor r = make_sparse(y.sites, testing::random_matrix(rng, y.sites->size(), y.channels));
  const Tensor g =
      c1.backward(bn.backward(pool.backward(c2.backward(c3.backward(r, run), run), run), run), run);
  return {y.values, g.values, c1.weight_grad(), c2.weight_grad(), c3.weight_grad()};
}

TEST(Determinism, GivenSameInputSeedAndThreads_WhenRunTwice_ThenBitIdentical) {
  const Result a = run_stack(2);
  const Result b = run_stack(2);
  EXPECT_EQ(a.out, b.out);
  EXPECT_EQ(a.grad_in, b.grad_in);
  EXPECT_EQ(a.grad_w1, b.grad_w1);
}

TEST(Determinism, GivenDifferentThreadCounts_WhenRun_ThenBitIdentical) {
  const Result one = run_stack(1);
  for (int threads : {2, 3}) {
    const Result many = run_stack(threads);
    EXPECT_EQ(one.out, many.out) << threads << " threads";
    EXPECT_EQ(one.grad_in, many.grad_in) << threads << " threads";
    EXPECT_EQ(one.grad_w1, many.grad_w1) << threads << " threads";
    EXPECT_EQ(one.grad_w2, many.grad_w2) << threads << " threads";
    EXPECT_EQ(one.grad_w3, many.grad_w3) << threads << " threads";
  }
}

}  // namespace
}  // namespace evrace::nn

namespace evrace::nn {
namespace {

// Small plane, many channels: the kernels split by output-channel blocks as well as by sites.
TEST(Determinism, GivenSmallPlaneWithManyChannels_WhenRunOnOneAndThreeThreads_ThenBitIdenticalAndMatchesReference) {
  const auto run_once = [](int threads) {
    Random rng(72);
    const Tensor x = testing::random_sparse(rng, 1, 11, 15, 128, 0.8);
    SubmanifoldConv3x3 conv(128, 192, true);
    conv.initialize(rng);
    conv.bias() = testing::random_matrix(rng, 1, 192, 0.5);
    std::unique_ptr<ThreadPool> tp = threads > 1 ? std::make_unique<ThreadPool>(threads) : nullptr;
    RunOptions run;
    run.record = true;
    run.pool = tp.get();
    const Tensor y = conv.forward(x, run);
    const reference::Plane want =
        reference::submanifold_conv3x3(reference::from_sparse(x), reference::conv_weight(conv.weight(), &conv.bias(), 128));
    testing::expect_matches(want, y, 1e-4);
    const Matrix r = testing::random_matrix(rng, y.sites->size(), 192);
    const Tensor g = conv.backward(make_sparse(y.sites, r), run);
    // The convolution without bias is linear in x, so <r, y - b> = <grad_x, x> (adjoint identity).
    const Matrix y0 = y.values.rowwise() - conv.bias().row(0);
    const double lhs = (r.cast<double>().array() * y0.cast<double>().array()).sum();
    const double rhs = (g.values.cast<double>().array() * x.values.cast<double>().array()).sum();
    EXPECT_NEAR(lhs, rhs, 1e-3 * (1.0 + std::abs(lhs)));
    return std::vector<Matrix>{y.values, g.values, conv.weight_grad()};
  };
  const auto one = run_once(1);
  const auto three = run_once(3);
  for (size_t i = 0; i < one.size(); ++i) EXPECT_EQ(one[i], three[i]) << "tensor " << i;
}

}  // namespace
}  // namespace evrace::nn
