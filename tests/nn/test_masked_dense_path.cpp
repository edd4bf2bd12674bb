// The dense path of the recurrent detector (full-plane convs masked to the active sets) against
// the sparse engine: same weights, same outputs and states within float rounding, over several
// recurrent steps; and its refusals.

#include <gtest/gtest.h>

#include <memory>

#include "evrace/nn/batch_norm_relu.hpp"
#include "evrace/nn/masked_dense_path.hpp"
#include "evrace/nn/models.hpp"
#include "nn_test_util.hpp"

namespace evrace::nn {
namespace {

ModelConfig tiny_config() { return testing::tiny_network_config(); }

// Non-trivial running statistics, so the eval-mode batch norms are not the identity.
void randomise_batch_norms(RecurrentDetector& model, Random& rng) {
  for (const auto& layer : model.backbone().layers()) {
    if (auto* bn = dynamic_cast<BatchNormReLU*>(layer.get())) {
      bn->running_mean() = testing::random_matrix(rng, 1, bn->channels(), 0.2);
      bn->running_var() = testing::random_matrix(rng, 1, bn->channels(), 0.5).array() + 1.0F;
      bn->gamma() = testing::random_matrix(rng, 1, bn->channels(), 0.3).array() + 1.0F;
      bn->beta() = testing::random_matrix(rng, 1, bn->channels(), 0.3);
    }
  }
}

void expect_close(const Matrix& a, const Matrix& b, float tol, const char* what) {
  ASSERT_EQ(a.rows(), b.rows()) << what;
  ASSERT_EQ(a.cols(), b.cols()) << what;
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    EXPECT_NEAR(a.data()[i], b.data()[i], tol * (1.0F + std::abs(b.data()[i]))) << what << " at " << i;
  }
}

TEST(MaskedDensePath, GivenSameWeights_WhenThreeStepsWithTwoLanes_ThenOutputsAndStatesMatchSparsePath) {
  Random rng(5);
  RecurrentDetector model(tiny_config());
  model.initialize(11);
  randomise_batch_norms(model, rng);
  RecurrentState sparse_state;
  RecurrentState dense_state;
  RunOptions run;
  for (int step = 0; step < 3; ++step) {
    // Density changes per step, so the GRU state's active set grows by union.
    const Tensor x = testing::random_sparse(rng, 2, 63, 95, 2, 0.03 + 0.05 * step);
    const Tensor sparse_out = model.forward(x, sparse_state, run);
    DensePathStats stats;
    const Tensor dense_out = masked_dense_forward(model, x, dense_state, run, &stats);
    expect_close(dense_out.values, sparse_out.values, 1e-4F, "output");
    ASSERT_EQ(dense_state.h.sites->sites(), sparse_state.h.sites->sites()) << "step " << step;
    expect_close(dense_state.h.values, sparse_state.h.values, 1e-4F, "state");
    EXPECT_GT(stats.multiply_adds, 0.0);
  }
  // The outputs are not trivially zero (the comparison above means something).
  EXPECT_GT(sparse_state.h.values.cwiseAbs().maxCoeff(), 1e-3F);
}

TEST(MaskedDensePath, GivenThreadPool_WhenForward_ThenSameAsOneThread) {
  Random rng(6);
  RecurrentDetector model(tiny_config());
  model.initialize(3);
  const Tensor x = testing::random_sparse(rng, 1, 63, 95, 2, 0.6);  // > 2048 pixels per plane
  RecurrentState one_state, two_state;
  RunOptions one;
  ThreadPool pool(2);
  RunOptions two;
  two.pool = &pool;
  const Tensor a = masked_dense_forward(model, x, one_state, one);
  const Tensor b = masked_dense_forward(model, x, two_state, two);
  EXPECT_EQ(a.values, b.values);
}

TEST(MaskedDensePath, GivenTrainingOrRecord_WhenForward_ThenRejected) {
  Random rng(7);
  RecurrentDetector model(tiny_config());
  const Tensor x = testing::random_sparse(rng, 1, 63, 95, 2, 0.1);
  RecurrentState state;
  RunOptions run;
  run.training = true;
  EXPECT_THROW(masked_dense_forward(model, x, state, run), std::invalid_argument);
  run.training = false;
  run.record = true;
  EXPECT_THROW(masked_dense_forward(model, x, state, run), std::invalid_argument);
}

TEST(MaskedDensePath, GivenInputOnAnotherPlane_WhenForward_ThenErrorNamesBothPlanes) {
  Random rng(8);
  RecurrentDetector model(tiny_config());
  const Tensor x = testing::random_sparse(rng, 1, 64, 95, 2, 0.1);
  RecurrentState state;
  try {
    masked_dense_forward(model, x, state, RunOptions{});
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("64 x 95"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("63 x 95"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace evrace::nn
