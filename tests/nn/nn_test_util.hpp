#pragma once
// Random tensors, comparisons against the dense reference and finite differences for the
// engine's tests.

#include <functional>
#include <string>

#include "dense_reference.hpp"
#include "evrace/nn/models.hpp"
#include "evrace/nn/random.hpp"
#include "evrace/nn/tensor.hpp"

namespace evrace::nn::testing {

// The paper network's structure at tiny channel counts on a 63 x 95 plane (grid 1 x 2).
ModelConfig tiny_network_config();

// Each site of the batch x rows x cols plane active with probability `density`.
ActiveSetPtr random_active_set(Random& rng, int batch, int rows, int cols, double density);
// Uniform in [-scale, scale].
Matrix random_matrix(Random& rng, Eigen::Index rows, Eigen::Index cols, double scale = 1.0);
Tensor random_sparse(Random& rng, int batch, int rows, int cols, int channels, double density);

// The optimised output has exactly the reference's active sites and values within
// tol * (1 + |reference|).
void expect_matches(const reference::Plane& expected, const Tensor& actual, double tol);

// sum over the active sites of `weights` of weights(i, c) * plane at that site.
double weighted_sum(const reference::Plane& plane, const Tensor& weights);

// (f(v + h) - f(v - h)) / 2h, restoring v.
double central_difference(double& v, const std::function<double()>& f, double h = 1e-6);

// |analytic - numeric| <= tol * (1 + |numeric|), with `what` in the failure message.
void expect_gradient(double analytic, double numeric, double tol, const std::string& what);

}  // namespace evrace::nn::testing
