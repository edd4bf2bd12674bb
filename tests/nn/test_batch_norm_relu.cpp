// Batch norm + ReLU: train and eval against the dense reference, running statistics, and
// gradients (through the batch statistics in training mode) against finite differences.

#include <gtest/gtest.h>

#include <cstring>
#include <string>

#include "dense_reference.hpp"
#include "evrace/nn/batch_norm_relu.hpp"
#include "evrace/nn/kernels.hpp"
#include "nn_test_util.hpp"

namespace evrace::nn {
namespace {

using testing::central_difference;
using testing::expect_gradient;
using testing::random_matrix;
using testing::random_sparse;
using testing::weighted_sum;

std::vector<double> to_vector(const Matrix& row) {
  std::vector<double> v;
  for (Eigen::Index c = 0; c < row.cols(); ++c) v.push_back(row(0, c));
  return v;
}

void randomise(BatchNormReLU& bn, Random& rng) {
  bn.gamma() = random_matrix(rng, 1, bn.channels(), 1.0);
  bn.gamma().array() += 1.5F;
  bn.beta() = random_matrix(rng, 1, bn.channels(), 0.5);
  bn.running_mean() = random_matrix(rng, 1, bn.channels(), 0.5);
  bn.running_var() = random_matrix(rng, 1, bn.channels(), 0.5);
  bn.running_var().array() += 1.0F;
}

TEST(BatchNormReLU, GivenTrainingMode_WhenForward_ThenMatchesReferenceAndUpdatesRunningStats) {
  Random rng(41);
  const Tensor x = random_sparse(rng, 2, 8, 9, 4, 0.4);
  BatchNormReLU bn(4);
  randomise(bn, rng);
  std::vector<double> mean = to_vector(bn.running_mean());
  std::vector<double> var = to_vector(bn.running_var());
  RunOptions run;
  run.training = true;
  const Tensor y = bn.forward(x, run);
  const reference::Plane want = reference::batch_norm_relu(
      reference::from_sparse(x), to_vector(bn.gamma()), to_vector(bn.beta()), mean, var, true);
  testing::expect_matches(want, y, 1e-5);
  for (int c = 0; c < 4; ++c) {
    EXPECT_NEAR(bn.running_mean()(0, c), mean[c], 1e-6);
    EXPECT_NEAR(bn.running_var()(0, c), var[c], 1e-6);
  }
}

TEST(BatchNormReLU, GivenEvalMode_WhenForward_ThenUsesRunningStatsAndLeavesThemUnchanged) {
  Random rng(42);
  const Tensor x = random_sparse(rng, 1, 7, 7, 3, 0.5);
  BatchNormReLU bn(3);
  randomise(bn, rng);
  const Matrix mean_before = bn.running_mean();
  std::vector<double> mean = to_vector(bn.running_mean());
  std::vector<double> var = to_vector(bn.running_var());
  const Tensor y = bn.forward(x, {});
  testing::expect_matches(reference::batch_norm_relu(reference::from_sparse(x), to_vector(bn.gamma()),
                                                     to_vector(bn.beta()), mean, var, false),
                          y, 1e-5);
  EXPECT_EQ(bn.running_mean(), mean_before);
}

TEST(BatchNormReLU, GivenEvalMode_WhenInferenceAndRecordingForward_ThenBitIdenticalOutputs) {
  // The inference forward is a one-pass copy of the recording one: validation during training
  // and the detector must see the same bits.
  Random rng(44);
  const Tensor x = random_sparse(rng, 2, 20, 30, 16, 0.3);
  BatchNormReLU bn(16);
  randomise(bn, rng);
  RunOptions infer;
  RunOptions record;
  record.record = true;
  const Tensor a = bn.forward(x, infer);
  const Tensor b = bn.forward(x, record);
  EXPECT_EQ(a.sites, x.sites);
  EXPECT_EQ(a.channels, 16);
  ASSERT_TRUE(a.values == b.values);
  EXPECT_EQ(bn.saved_count(), 1U);
  EXPECT_GT((a.values.array() > 0.0F).count(), 0);
  EXPECT_GT((a.values.array() == 0.0F).count(), 0);  // the ReLU clips some
}

TEST(BatchNormReLU, GivenKnownBatch_WhenTraining_ThenRunningVarianceIsUnbiased) {
  const ActiveSetPtr sites = ActiveSet::create(1, 2, 1, {{0, 0, 0}, {0, 0, 1}});
  Matrix v(2, 1);
  v << 1.0F, 3.0F;  // mean 2, biased var 1, unbiased var 2
  BatchNormReLU bn(1);
  RunOptions run;
  run.training = true;
  bn.forward(make_sparse(sites, v), run);
  EXPECT_FLOAT_EQ(bn.running_mean()(0, 0), 0.02F);
  EXPECT_FLOAT_EQ(bn.running_var()(0, 0), 0.99F + 0.02F);
}

void check_gradients(bool training) {
  Random rng(training ? 43 : 44);
  const Tensor x = random_sparse(rng, 2, 6, 7, 3, 0.5);
  BatchNormReLU bn(3);
  randomise(bn, rng);
  const std::vector<double> start_mean = to_vector(bn.running_mean());
  const std::vector<double> start_var = to_vector(bn.running_var());
  RunOptions run;
  run.training = training;
  run.record = true;
  const Tensor y = bn.forward(x, run);
  const Tensor r = make_sparse(y.sites, random_matrix(rng, y.sites->size(), y.channels));
  const Tensor grad_in = bn.backward(r, run);
  reference::Plane in = reference::from_sparse(x);
  std::vector<double> gamma = to_vector(bn.gamma());
  std::vector<double> beta = to_vector(bn.beta());
  const auto loss = [&] {
    std::vector<double> m = start_mean, v = start_var;
    return weighted_sum(reference::batch_norm_relu(in, gamma, beta, m, v, training), r);
  };
  for (int32_t i = 0; i < x.sites->size(); ++i) {
    const Site& s = x.sites->sites()[i];
    for (int c = 0; c < 3; ++c) {
      expect_gradient(grad_in.values(i, c), central_difference(in.at(s.batch, c, s.row, s.col), loss),
                      1e-3, "site " + std::to_string(i) + " channel " + std::to_string(c));
    }
  }
  const std::vector<Parameter> params = bn.parameters();
  for (int c = 0; c < 3; ++c) {
    expect_gradient((*params[0].grad)(0, c), central_difference(gamma[c], loss), 1e-3, "gamma");
    expect_gradient((*params[1].grad)(0, c), central_difference(beta[c], loss), 1e-3, "beta");
  }
}

TEST(BatchNormReLU, GivenTrainingMode_WhenBackward_ThenGradientsThroughBatchStatsMatchFiniteDifferences) {
  check_gradients(true);
}

TEST(BatchNormReLU, GivenEvalMode_WhenBackward_ThenGradientsMatchFiniteDifferences) {
  check_gradients(false);
}

TEST(BatchNormReLU, GivenDenseVectors_WhenTraining_ThenNormalisesOverSamples) {
  Matrix v(4, 2);
  v << 1, 10, 2, 20, 3, 30, 4, 40;
  BatchNormReLU bn(2);
  RunOptions run;
  run.training = true;
  const Tensor y = bn.forward(make_dense(v, 2, 1, 1), run);
  // Column 0 normalised: (x - 2.5) / sqrt(1.25 + 1e-4), negatives clipped.
  EXPECT_EQ(y.values(0, 0), 0.0F);
  EXPECT_NEAR(y.values(3, 0), 1.5 / std::sqrt(1.25 + 1e-4), 1e-6);
  EXPECT_NEAR(y.values(3, 1), 15.0 / std::sqrt(125.0 + 1e-4), 1e-6);
}

// Forward output, input gradient and parameter gradients under one kernel set.
struct BnResults {
  Matrix y, gx, gamma_grad, beta_grad;
};
BnResults run_bn(int channels, bool training, KernelSet set) {
  const KernelSet saved = active_kernel_set();
  set_kernel_set(set);
  Random rng(static_cast<uint64_t>(channels) * 10 + (training ? 1 : 0));
  const Tensor x = random_sparse(rng, 2, 13, 17, channels, 0.5);
  BatchNormReLU bn(channels);
  randomise(bn, rng);
  RunOptions run;
  run.training = training;
  run.record = true;
  BnResults out;
  const Tensor y = bn.forward(x, run);
  const Tensor g = make_sparse(y.sites, random_matrix(rng, y.sites->size(), channels));
  out.gx = bn.backward(g, run).values;
  out.y = y.values;
  const std::vector<Parameter> params = bn.parameters();
  out.gamma_grad = *params[0].grad;
  out.beta_grad = *params[1].grad;
  set_kernel_set(saved);
  return out;
}

bool same_bits(const Matrix& a, const Matrix& b) {
  return a.rows() == b.rows() && a.cols() == b.cols() &&
         std::memcmp(a.data(), b.data(), sizeof(float) * static_cast<size_t>(a.size())) == 0;
}

TEST(BatchNormReLU, GivenEveryKernelSet_WhenForwardAndBackward_ThenBitIdentical) {
  // The statistics and backward loops run 2 channels per vector in the portable set and 4 in the
  // vector sets, with scalar tails: 1, 7 and 16 channels take different splits of the same sums.
  for (const int channels : {1, 7, 16}) {
    for (const bool training : {true, false}) {
      const BnResults want = run_bn(channels, training, KernelSet::kPortable);
      for (const KernelSet set : {KernelSet::kAvx2, KernelSet::kAvx512}) {
        if (!kernel_set_supported(set)) continue;
        const BnResults got = run_bn(channels, training, set);
        const std::string what = std::to_string(channels) + " channels, " +
                                 (training ? "training, " : "eval, ") + kernel_set_name(set);
        EXPECT_TRUE(same_bits(want.y, got.y)) << what;
        EXPECT_TRUE(same_bits(want.gx, got.gx)) << what;
        EXPECT_TRUE(same_bits(want.gamma_grad, got.gamma_grad)) << what;
        EXPECT_TRUE(same_bits(want.beta_grad, got.beta_grad)) << what;
      }
    }
  }
}

}  // namespace
}  // namespace evrace::nn
