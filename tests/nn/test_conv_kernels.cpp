// Each path of the rulebook convolution kernels against the dense reference: the fused im2col
// GEMM (few channels read: Cin forward, Cout for the input gradient), the per-offset gathers, and
// the in-place short cut for consecutive pair ranges (the centre offset; full rows of a dense
// plane), with each kernel set the CPU has (portable; AVX2/FMA and AVX-512 row-pointer GEMMs, which
// must also agree bit for bit). Channel counts
// are chosen on both sides of the im2col limit (4) and of the vector kernels' multiple of 8
// (16 + 8 columns), planes with several work chunks and a second thread.

#include <gtest/gtest.h>

#include <memory>
#include <vector>
#include <string>

#include "dense_reference.hpp"
#include "evrace/nn/kernels.hpp"
#include "evrace/nn/strided_conv3x3.hpp"
#include "evrace/nn/submanifold_conv3x3.hpp"
#include "nn_test_util.hpp"

namespace evrace::nn {
namespace {

using testing::random_matrix;
using testing::random_sparse;

struct Case {
  int cin, cout;
  double density;
  int threads;
};

std::string describe(const Case& c) {
  return std::to_string(c.cin) + "->" + std::to_string(c.cout) + " density " + std::to_string(c.density) + " threads " +
         std::to_string(c.threads);
}

// Forward against the reference; input and weight gradients against the reference's adjoint
// (the backward of a linear map: <conv(x), r> differentiated exactly, no finite differences
// needed because the reference is linear in x and w).
void check(Conv3x3& conv, const Tensor& x, bool submanifold, int threads, const std::string& what) {
  Random rng(99);
  conv.initialize(rng);
  if (conv.has_bias()) conv.bias() = random_matrix(rng, 1, conv.out_channels());
  std::unique_ptr<ThreadPool> pool = threads > 1 ? std::make_unique<ThreadPool>(threads) : nullptr;
  RunOptions run;
  run.record = true;
  run.pool = pool.get();
  const Tensor y = conv.forward(x, run);
  const reference::ConvWeight w =
      reference::conv_weight(conv.weight(), conv.has_bias() ? &conv.bias() : nullptr, conv.in_channels());
  const reference::Plane in = reference::from_sparse(x);
  const reference::Plane want = submanifold ? reference::submanifold_conv3x3(in, w) : reference::strided_conv3x3(in, w);
  testing::expect_matches(want, y, 1e-5);

  const Tensor r = make_sparse(y.sites, random_matrix(rng, y.sites->size(), y.channels));
  conv.zero_grad();
  const Tensor gx = conv.backward(r, run);
  // Linear in x: d<conv(x), r>/dx(i, c) = <conv(e_ic) - conv(0), r>, computed on the reference by
  // the one-hot input (bias cancels out).
  const reference::ConvWeight w0 = reference::conv_weight(conv.weight(), nullptr, conv.in_channels());
  const auto response = [&](const reference::Plane& p) {
    return testing::weighted_sum(submanifold ? reference::submanifold_conv3x3(p, w0) : reference::strided_conv3x3(p, w0), r);
  };
  reference::Plane probe = in;
  for (double& v : probe.values) v = 0.0;
  const int stride = std::max(1, x.sites->size() * x.channels / 30);  // about 30 probes
  for (int32_t i = 0; i < x.sites->size(); ++i) {
    const Site& s = x.sites->sites()[i];
    for (int c = 0; c < x.channels; ++c) {
      if ((i * x.channels + c) % stride != 0) continue;
      probe.at(s.batch, c, s.row, s.col) = 1.0;
      testing::expect_gradient(gx.values(i, c), response(probe), 1e-4, what + ": input site " + std::to_string(i));
      probe.at(s.batch, c, s.row, s.col) = 0.0;
    }
  }
  // Linear in w: dL/dw(j) = <conv_{e_j}(x), r> with a one-hot weight, no bias.
  reference::ConvWeight one_hot = w0;
  for (double& v : one_hot.w) v = 0.0;
  const size_t wstride = std::max<size_t>(1, one_hot.w.size() / 30);
  for (size_t j = 0; j < one_hot.w.size(); j += wstride) {
    one_hot.w[j] = 1.0;
    const double want_g = testing::weighted_sum(
        submanifold ? reference::submanifold_conv3x3(in, one_hot) : reference::strided_conv3x3(in, one_hot), r);
    one_hot.w[j] = 0.0;
    const auto row = static_cast<Eigen::Index>(j / static_cast<size_t>(conv.out_channels()));
    const auto col = static_cast<Eigen::Index>(j % static_cast<size_t>(conv.out_channels()));
    testing::expect_gradient(conv.weight_grad()(row, col), want_g, 1e-4, what + ": weight " + std::to_string(j));
  }
}

// Every kernel set the CPU runs; callers restore the default afterwards.
std::vector<KernelSet> kernel_modes() {
  std::vector<KernelSet> sets;
  for (const KernelSet s : {KernelSet::kPortable, KernelSet::kAvx2, KernelSet::kAvx512}) {
    if (kernel_set_supported(s)) sets.push_back(s);
  }
  return sets;
}

// Forward, input gradient and weight gradient of one conv under one kernel set.
struct ConvResults {
  Matrix y, gx, gw;
};
ConvResults run_conv(Conv3x3& conv, const Tensor& x, KernelSet set, int threads) {
  const KernelSet saved = active_kernel_set();
  set_kernel_set(set);
  std::unique_ptr<ThreadPool> pool = threads > 1 ? std::make_unique<ThreadPool>(threads) : nullptr;
  RunOptions run;
  run.record = true;
  run.pool = pool.get();
  ConvResults out;
  const Tensor y = conv.forward(x, run);
  Random rng(7);
  const Tensor r = make_sparse(y.sites, random_matrix(rng, y.sites->size(), y.channels));
  conv.zero_grad();
  out.gx = conv.backward(r, run).values;
  out.y = y.values;
  out.gw = conv.weight_grad();
  set_kernel_set(saved);
  return out;
}

TEST(ConvKernels, GivenChannelsAroundTheKernelLimits_WhenSubmanifold_ThenMatchesReference) {
  // (2, 16): fused forward; (6, 3): fused input gradient; (8, 16), (16, 24): vector-kernel widths
  // 8 and 16 + 8; (7, 9): neither. Density 1.0 makes whole rows consecutive (in-place short cut).
  const KernelSet saved = active_kernel_set();
  for (const KernelSet set : kernel_modes()) {
    set_kernel_set(set);
    for (const Case c : {Case{2, 16, 0.3, 1}, Case{6, 3, 0.3, 2}, Case{8, 16, 0.3, 2}, Case{16, 24, 0.4, 1},
                         Case{7, 9, 0.4, 2}, Case{5, 6, 1.0, 1}, Case{8, 8, 1.0, 2}}) {
      Random rng(static_cast<uint64_t>(c.cin * 100 + c.cout));
      const Tensor x = random_sparse(rng, 2, 23, 29, c.cin, c.density);  // > 256 sites: several chunks
      SubmanifoldConv3x3 conv(c.cin, c.cout, true);
      check(conv, x, true, c.threads, "submanifold " + describe(c) + " " + kernel_set_name(set));
    }
  }
  set_kernel_set(saved);
}

TEST(ConvKernels, GivenChannelsAroundTheKernelLimits_WhenStrided_ThenMatchesReference) {
  const KernelSet saved = active_kernel_set();
  for (const KernelSet set : kernel_modes()) {
    set_kernel_set(set);
    for (const Case c : {Case{2, 7, 0.4, 1}, Case{7, 2, 0.5, 2}, Case{8, 16, 0.5, 2}, Case{6, 6, 1.0, 2}}) {
      Random rng(static_cast<uint64_t>(c.cin * 10 + c.cout));
      const Tensor x = random_sparse(rng, 2, 41, 45, c.cin, c.density);
      StridedConv3x3 conv(c.cin, c.cout, false);
      check(conv, x, false, c.threads, "strided " + describe(c) + " " + kernel_set_name(set));
    }
  }
  set_kernel_set(saved);
}

TEST(ConvKernels, GivenVectorKernels_WhenRunWithOneAndThreeThreads_ThenBitIdentical) {
  if (!vector_kernels_supported()) GTEST_SKIP() << "CPU without AVX2/FMA: the vector kernels do not exist here";
  Random rng(4);
  const Tensor x = random_sparse(rng, 1, 40, 50, 16, 0.5);
  SubmanifoldConv3x3 conv(16, 32, true);
  conv.initialize(rng);
  ThreadPool three(3);
  RunOptions one_run, three_run;
  three_run.pool = &three;
  EXPECT_EQ(conv.forward(x, one_run).values, conv.forward(x, three_run).values);
}

TEST(ConvKernels, GivenAvx512AndAvx2_WhenEveryTailWidth_ThenBitIdentical) {
  if (!kernel_set_supported(KernelSet::kAvx512)) GTEST_SKIP() << "CPU without AVX-512F: that kernel set does not exist here";
  // Output widths 8..88 cover every column tail of both forward panels (32, 16, masked 8) and
  // of the weight-gradient panels (64, then 1-3 vectors with or without a masked 8); 13 rows and
  // more than 12 pairs per offset cover the row tails (4, 2, 1).
  for (const int cout : {8, 16, 24, 32, 40, 56, 64, 72, 88}) {
    for (const int cin : {8, 13 * 8}) {
      Random rng(static_cast<uint64_t>(cout * 1000 + cin));
      const Tensor x = random_sparse(rng, 2, 23, 29, cin, 0.3);
      SubmanifoldConv3x3 conv(cin, cout, true);
      conv.initialize(rng);
      const ConvResults a = run_conv(conv, x, KernelSet::kAvx2, 1);
      const ConvResults b = run_conv(conv, x, KernelSet::kAvx512, 2);
      const std::string what = std::to_string(cin) + "->" + std::to_string(cout);
      EXPECT_EQ(a.y, b.y) << what << " forward";
      EXPECT_EQ(a.gx, b.gx) << what << " input gradient";
      EXPECT_EQ(a.gw, b.gw) << what << " weight gradient";
    }
  }
}

TEST(ConvKernels, GivenAKernelSetTheCpuLacks_WhenSelected_ThenFallsBackToTheWidestBelow) {
  const KernelSet saved = active_kernel_set();
  set_kernel_set(KernelSet::kAvx512);
  EXPECT_EQ(active_kernel_set(), kernel_set_supported(KernelSet::kAvx512) ? KernelSet::kAvx512 : widest_kernel_set());
  set_vector_kernels(false);
  EXPECT_EQ(active_kernel_set(), KernelSet::kPortable);
  EXPECT_FALSE(vector_kernels_active());
  set_vector_kernels(true);
  EXPECT_EQ(active_kernel_set(), widest_kernel_set());
  set_kernel_set(saved);
}

}  // namespace
}  // namespace evrace::nn
