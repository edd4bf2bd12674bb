// HalfWeights and Linear's half inference path: the half copy is made only from weights that are
// exactly halves, its product matches a double-precision reference of the same terms, it is
// bit-identical for any thread count, and anything that can change the weights drops it.

#include <gtest/gtest.h>

#include <cmath>

#include "evrace/nn/half.hpp"
#include "evrace/nn/half_weights.hpp"
#include "evrace/nn/linear.hpp"
#include "nn_test_util.hpp"

namespace evrace::nn {
namespace {

Matrix halves(Random& rng, Eigen::Index rows, Eigen::Index cols) {
  Matrix m = testing::random_matrix(rng, rows, cols, 0.5);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = half_to_float(float_to_half(m.data()[i]));
  return m;
}

TEST(HalfWeights, GivenWeightThatIsNotAHalf_WhenExactCopy_ThenNone) {
  Random rng(1);
  Matrix w = halves(rng, 5, 9);
  ASSERT_TRUE(HalfWeights::exact_copy(w).has_value());
  w(3, 7) = 0.1F;  // not a binary16 value
  EXPECT_FALSE(HalfWeights::exact_copy(w).has_value());
}

TEST(HalfWeights, GivenPanelsWithTail_WhenMultiply_ThenMatchesDoubleReferenceAndAnyThreadCount) {
  if (!half_weights_supported()) GTEST_SKIP() << "CPU without AVX2 + FMA + F16C: the float path is used there";
  Random rng(2);
  // 130 columns: two full 64-column panels and a 2-column tail padded to 8.
  const Matrix w = halves(rng, 37, 130);
  const Matrix x = testing::random_matrix(rng, 2, 37, 1.0);
  const auto half = HalfWeights::exact_copy(w);
  ASSERT_TRUE(half.has_value());
  EXPECT_EQ(half->rows(), 37);
  EXPECT_EQ(half->cols(), 130);
  Matrix y;
  half->multiply(x, y, nullptr);
  ASSERT_EQ(y.rows(), 2);
  ASSERT_EQ(y.cols(), 130);
  for (Eigen::Index j = 0; j < 2; ++j) {
    for (Eigen::Index c = 0; c < 130; ++c) {
      double ref = 0;
      for (Eigen::Index k = 0; k < 37; ++k) ref += double(x(j, k)) * double(w(k, c));
      EXPECT_NEAR(y(j, c), ref, 1e-5 * (1 + std::abs(ref))) << j << "," << c;
    }
  }
  ThreadPool pool(2);
  Matrix y2;
  half->multiply(x, y2, &pool);
  EXPECT_TRUE(y2 == y);
}

TEST(LinearHalfWeights, GivenFloatWeights_WhenUseHalfWeights_ThenRefusedAndForwardUnchanged) {
  Random rng(3);
  Linear fc(12, 16, true, "fc");
  fc.initialize(rng);
  EXPECT_FALSE(fc.use_half_weights());
  EXPECT_FALSE(fc.half_weights_active());
}

TEST(LinearHalfWeights, GivenHalfWeights_WhenInference_ThenCloseToFloatPathAndRecordingForwardUsesFloats) {
  if (!half_weights_supported()) GTEST_SKIP() << "CPU without AVX2 + FMA + F16C: the float path is used there";
  Random rng(4);
  Linear fc(40, 72, true, "fc");
  fc.weight() = halves(rng, 40, 72);
  fc.bias() = testing::random_matrix(rng, 1, 72, 0.1);
  const Tensor x = make_dense(testing::random_matrix(rng, 1, 40, 1.0), 40, 1, 1);
  RunOptions infer;
  const Tensor float_out = fc.forward(x, infer);
  ASSERT_TRUE(fc.use_half_weights());
  const Tensor half_out = fc.forward(x, infer);
  for (Eigen::Index c = 0; c < 72; ++c) {
    EXPECT_NEAR(half_out.values(0, c), float_out.values(0, c), 1e-5F * (1 + std::abs(float_out.values(0, c))));
  }
  RunOptions record;
  record.record = true;
  const Tensor recorded = fc.forward(x, record);
  EXPECT_TRUE(recorded.values == float_out.values);  // training keeps the float product
  fc.clear_saved();
  // A batch above kHalfBatch takes the float GEMM as well.
  const Tensor batch = make_dense(testing::random_matrix(rng, 3, 40, 1.0), 40, 1, 1);
  Matrix expected = batch.values * fc.weight().eval();
  EXPECT_FALSE(fc.half_weights_active());  // weight() is a mutable accessor: it drops the copy
  ASSERT_TRUE(fc.use_half_weights());
  expected.rowwise() += fc.bias().row(0);
  EXPECT_TRUE(fc.forward(batch, infer).values == expected);
}

TEST(LinearHalfWeights, GivenHalfCopy_WhenParametersTaken_ThenCopyDropped) {
  if (!half_weights_supported()) GTEST_SKIP() << "CPU without AVX2 + FMA + F16C: the float path is used there";
  Random rng(5);
  Linear fc(8, 8, true, "fc");
  fc.weight() = halves(rng, 8, 8);
  ASSERT_TRUE(fc.use_half_weights());
  const std::vector<Parameter> p = fc.parameters();  // an optimiser or loader may now write them
  EXPECT_FALSE(fc.half_weights_active());
  (*p[0].value)(0, 0) = 0.25F;
  const Tensor x = make_dense(Matrix::Constant(1, 8, 1.0F), 8, 1, 1);
  RunOptions infer;
  const Tensor out = fc.forward(x, infer);
  Matrix expected = x.values * fc.weight().eval();
  expected.rowwise() += fc.bias().row(0);
  EXPECT_TRUE(out.values == expected);
}

}  // namespace
}  // namespace evrace::nn
