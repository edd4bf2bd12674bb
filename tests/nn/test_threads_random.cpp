// The thread pool and the portable random numbers.

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "evrace/nn/random.hpp"
#include "evrace/nn/thread_pool.hpp"

namespace evrace::nn {
namespace {

TEST(ThreadPool, GivenTasks_WhenRun_ThenEachRunsExactlyOnceAcrossRepeatedRuns) {
  ThreadPool pool(3);
  for (int round = 0; round < 50; ++round) {
    std::vector<std::atomic<int>> hits(97);
    pool.run(97, [&](int t) { hits[t].fetch_add(1); });
    for (auto& h : hits) ASSERT_EQ(h.load(), 1);
  }
}

TEST(ThreadPool, GivenThrowingTask_WhenRun_ThenExceptionReachesCaller) {
  ThreadPool pool(2);
  EXPECT_THROW(pool.run(10, [](int t) {
    if (t == 7) throw std::runtime_error("task 7");
  }),
               std::runtime_error);
  int sum = 0;
  pool.run(1, [&](int) { sum = 1; });  // still usable
  EXPECT_EQ(sum, 1);
}

TEST(ThreadPool, GivenZeroThreads_WhenConstructed_ThenError) {
  EXPECT_THROW(ThreadPool(0), std::invalid_argument);
}

TEST(Random, GivenSameSeed_WhenDrawing_ThenSameSequenceAndNormalMoments) {
  Random a(5), b(5);
  double sum = 0.0, sq = 0.0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double x = a.normal();
    ASSERT_EQ(x, b.normal());
    sum += x;
    sq += x * x;
  }
  EXPECT_NEAR(sum / n, 0.0, 0.01);
  EXPECT_NEAR(sq / n, 1.0, 0.01);
  Random c(6);
  EXPECT_NE(Random(5).normal(), c.normal());
}

TEST(Random, GivenUniform_WhenDrawing_ThenInUnitIntervalFromTheStandardEngine) {
  Random r(42);
  std::mt19937_64 engine(42);
  for (int i = 0; i < 1000; ++i) {
    const double u = r.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    ASSERT_EQ(u, static_cast<double>(engine() >> 11) * 0x1.0p-53);
  }
}

}  // namespace
}  // namespace evrace::nn

#include "evrace/nn/allocator_tuning.hpp"

namespace evrace::nn {
namespace {

TEST(AllocatorTuning, GivenGlibc_WhenTuned_ThenAccepted) {
#if defined(__GLIBC__)
  EXPECT_TRUE(tune_allocator_for_inference());
#else
  EXPECT_FALSE(tune_allocator_for_inference());
#endif
}

}  // namespace
}  // namespace evrace::nn
