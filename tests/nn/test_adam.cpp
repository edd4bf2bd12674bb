// Adam against hand-computed steps, bias correction, state save/load.

#include <gtest/gtest.h>

#include <sstream>

#include "evrace/nn/adam.hpp"

namespace evrace::nn {
namespace {

TEST(Adam, GivenDefaults_WhenConstructed_ThenSpecHyperParameters) {
  Matrix v(1, 1), g(1, 1);
  Adam adam({{"p", &v, &g}});
  EXPECT_EQ(adam.options().learning_rate, 1e-4);
  EXPECT_EQ(adam.options().beta1, 0.9);
  EXPECT_EQ(adam.options().beta2, 0.999);
  EXPECT_EQ(adam.options().epsilon, 1e-8);
}

TEST(Adam, GivenThreeGradients_WhenStepped_ThenHandComputedBiasCorrectedUpdates) {
  Matrix v = Matrix::Constant(1, 1, 1.0F), g(1, 1);
  AdamOptions o;
  o.learning_rate = 0.01;
  Adam adam({{"p", &v, &g}}, o);
  // t=1, g=0.5: m=0.05, v=0.00025, m^=0.5, v^=0.25: step lr * 0.5 / (0.5 + eps) = 0.01.
  g(0, 0) = 0.5F;
  adam.step();
  EXPECT_NEAR(v(0, 0), 0.99, 1e-7);
  // t=2, g=-1: m=-0.055, v=0.00124975, m^=-0.055/0.19=-0.289474, v^=0.00124975/0.001999=0.625188:
  // step 0.01 * -0.289474 / 0.790688 = -0.00366104.
  g(0, 0) = -1.0F;
  adam.step();
  EXPECT_NEAR(v(0, 0), 0.993661035, 1e-6);
  // t=3, g=0.25: m^=-0.0904059, v^=0.437437: step -0.00136691.
  g(0, 0) = 0.25F;
  adam.step();
  EXPECT_NEAR(v(0, 0), 0.995027942, 1e-6);
  EXPECT_EQ(adam.steps(), 3);
}

TEST(Adam, GivenLearningRateScales_WhenStepped_ThenEachParameterMovesAsAloneAtItsScaledRate) {
  // Two parameters at scales 1 and 3 move exactly as each would alone at lr and 3 lr.
  Matrix a = Matrix::Constant(2, 2, 0.5F), b = a, ga = Matrix::Constant(2, 2, 0.2F), gb = ga;
  Matrix a1 = a, b1 = b, ga1 = ga, gb1 = gb;
  AdamOptions o;
  o.learning_rate = 1e-3;
  Adam both({{"a", &a, &ga}, {"b", &b, &gb}}, o);
  both.set_learning_rate_scales({1.0, 3.0});
  Adam alone_a({{"a", &a1, &ga1}}, o);
  AdamOptions o3 = o;
  o3.learning_rate = 3e-3;
  Adam alone_b({{"b", &b1, &gb1}}, o3);
  for (float g : {0.2F, -0.7F, 0.1F}) {
    ga.setConstant(g), gb.setConstant(g), ga1.setConstant(g), gb1.setConstant(g);
    both.step(), alone_a.step(), alone_b.step();
  }
  EXPECT_EQ(a, a1);
  EXPECT_EQ(b, b1);
  EXPECT_NE(a, b);
}

TEST(Adam, GivenBadLearningRateScales_WhenSet_ThenTheErrorNamesTheParameterOrCount) {
  Matrix v(1, 1), g(1, 1);
  Adam adam({{"head.fc1.weight", &v, &g}});
  try {
    adam.set_learning_rate_scales({0.0});
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("head.fc1.weight"), std::string::npos) << e.what();
  }
  EXPECT_THROW(adam.set_learning_rate_scales({1.0, 2.0}), std::invalid_argument);
  EXPECT_EQ(adam.learning_rate_scales(), std::vector<double>{1.0});
}

TEST(Adam, GivenSavedState_WhenLoadedIntoAFreshOptimiser_ThenTheNextStepIsIdentical) {
  Matrix a = Matrix::Constant(2, 3, 0.5F), ga = Matrix::Constant(2, 3, 0.1F);
  Matrix b = a, gb = ga;
  Adam first({{"w", &a, &ga}});
  first.step();
  first.step();
  std::stringstream state;
  first.save(state);
  b = a;
  Adam second({{"w", &b, &gb}});
  second.load(state, "state.bin");
  EXPECT_EQ(second.steps(), 2);
  ga.setConstant(-0.3F);
  gb.setConstant(-0.3F);
  first.step();
  second.step();
  EXPECT_EQ(a, b);
}

TEST(Adam, GivenStateOfAnotherModel_WhenLoaded_ThenErrorNamesSourceAndParameter) {
  Matrix a(2, 3), ga(2, 3), c(3, 2), gc(3, 2);
  a.setZero();
  ga.setZero();
  Adam first({{"w", &a, &ga}});
  std::stringstream state;
  first.save(state);
  const std::string bytes = state.str();
  Adam other({{"w", &c, &gc}});
  std::stringstream s1(bytes);
  try {
    other.load(s1, "opt.bin");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("opt.bin: parameter 'w' is 2 x 3"), std::string::npos) << e.what();
  }
  std::stringstream s2(bytes.substr(0, bytes.size() - 5));
  Adam same({{"w", &a, &ga}});
  try {
    same.load(s2, "opt.bin");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
  EXPECT_EQ(same.steps(), 0);
}

}  // namespace
}  // namespace evrace::nn
