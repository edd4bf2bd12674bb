// Shared helpers of the engine tests.

#include "nn_test_util.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace evrace::nn::testing {

ModelConfig tiny_network_config() {
  ModelConfig c;
  c.rows = 63;  // 63 -> 31 -> 15 -> 7 -> 3 -> 1
  c.cols = 95;  // 95 -> 47 -> 23 -> 11 -> 5 -> 2
  c.channels = {3, 4, 5, 6, 7};
  c.reduce_channels = 5;
  c.hidden_features = 9;
  return c;
}

ActiveSetPtr random_active_set(Random& rng, int batch, int rows, int cols, double density) {
  std::vector<Site> sites;
  for (int b = 0; b < batch; ++b)
    for (int r = 0; r < rows; ++r)
      for (int c = 0; c < cols; ++c)
        if (rng.uniform() < density) sites.push_back({b, r, c});
  return ActiveSet::create(rows, cols, batch, std::move(sites));
}

Matrix random_matrix(Random& rng, Eigen::Index rows, Eigen::Index cols, double scale) {
  Matrix m(rows, cols);
  for (Eigen::Index r = 0; r < rows; ++r)
    for (Eigen::Index c = 0; c < cols; ++c)
      m(r, c) = static_cast<float>(scale * (2.0 * rng.uniform() - 1.0));
  return m;
}

Tensor random_sparse(Random& rng, int batch, int rows, int cols, int channels, double density) {
  ActiveSetPtr sites = random_active_set(rng, batch, rows, cols, density);
  Matrix values = random_matrix(rng, sites->size(), channels);
  return make_sparse(sites, std::move(values));
}

void expect_matches(const reference::Plane& expected, const Tensor& actual, double tol) {
  ASSERT_TRUE(actual.is_sparse());
  ASSERT_EQ(actual.rows, expected.rows);
  ASSERT_EQ(actual.cols, expected.cols);
  ASSERT_EQ(actual.channels, expected.channels);
  reference::Plane seen(expected.batch, 1, expected.rows, expected.cols);
  for (int32_t i = 0; i < actual.sites->size(); ++i) {
    const Site& s = actual.sites->sites()[i];
    ASSERT_TRUE(expected.active(s.batch, s.row, s.col))
        << "site " << i << " (" << s.batch << ", " << s.row << ", " << s.col
        << ") is active but the reference's is not";
    seen.set_active(s.batch, s.row, s.col, true);
    for (int c = 0; c < actual.channels; ++c) {
      const double want = expected.at(s.batch, c, s.row, s.col);
      ASSERT_NEAR(actual.values(i, c), want, tol * (1.0 + std::abs(want)))
          << "site " << i << " channel " << c;
    }
  }
  EXPECT_EQ(seen.mask, expected.mask) << "the reference has active sites the engine lacks";
}

double weighted_sum(const reference::Plane& plane, const Tensor& weights) {
  double sum = 0.0;
  for (int32_t i = 0; i < weights.sites->size(); ++i) {
    const Site& s = weights.sites->sites()[i];
    for (int c = 0; c < weights.channels; ++c) {
      sum += static_cast<double>(weights.values(i, c)) * plane.at(s.batch, c, s.row, s.col);
    }
  }
  return sum;
}

double central_difference(double& v, const std::function<double()>& f, double h) {
  const double saved = v;
  v = saved + h;
  const double plus = f();
  v = saved - h;
  const double minus = f();
  v = saved;
  return (plus - minus) / (2.0 * h);
}

void expect_gradient(double analytic, double numeric, double tol, const std::string& what) {
  EXPECT_NEAR(analytic, numeric, tol * (1.0 + std::abs(numeric))) << what;
}

}  // namespace evrace::nn::testing
