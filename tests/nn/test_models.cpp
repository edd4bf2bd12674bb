// The three networks: exact parameter counts, SPEC.md's plane arithmetic, the input adapter,
// per-lane state and reset, stage-3 carry-over, determinism of initialisation and threads.

#include <gtest/gtest.h>

#include "evrace/nn/conv3x3.hpp"
#include "evrace/nn/models.hpp"
#include "nn_test_util.hpp"

namespace evrace::nn {
namespace {

ModelConfig tiny_config() {
  ModelConfig c;
  c.rows = 63;  // 63 -> 31 -> 15 -> 7 -> 3 -> 1
  c.cols = 95;  // 95 -> 47 -> 23 -> 11 -> 5 -> 2
  c.channels = {2, 3, 3, 4, 4};
  c.reduce_channels = 4;
  c.hidden_features = 6;
  return c;
}

TEST(Models, GivenPaperSizes_WhenCountingParameters_ThenExactlyTheSpecCounts) {
  RecurrentDetector recurrent;
  EXPECT_EQ(recurrent.parameter_count(), 14880353);
  SparseVgg sparse;
  EXPECT_EQ(sparse.parameter_count(), 11340641);
  // Dense VGG: the sparse VGG's blocks (no conv bias, BN gamma/beta) with a 256->512 reduce
  // conv and FC 17920->1024->385: 11,340,641 - (589,824 + 512) + (1,179,648 + 1,024)
  // + (17,920 - 8,960) * 1,024 = 21,106,017.
  DenseVgg dense;
  EXPECT_EQ(dense.parameter_count(), 21106017);
  EXPECT_EQ(ModelConfig::paper().outputs(), 385);
}

TEST(Models, GivenPaperPlane_WhenForward_ThenStagePlanesFollowSpecArithmetic) {
  const ModelConfig c = ModelConfig::paper();
  EXPECT_EQ(c.grid_rows(), 5);
  EXPECT_EQ(c.grid_cols(), 7);
  SparseVgg model;
  model.initialize(1);
  const std::vector<Site> sites{{0, 0, 0}, {0, 100, 200}, {0, 190, 254}};
  const std::vector<float> features{1, 0, 0, 2, 3, 1};
  Tensor x = make_input(191, 255, 1, sites, features);
  RunOptions run;
  std::vector<std::pair<int32_t, int32_t>> planes;
  for (const auto& layer : model.backbone().layers()) {
    x = layer->forward(x, run);
    if (layer->name().ends_with("pool") || layer->name() == "reduce.conv") planes.emplace_back(x.rows, x.cols);
  }
  const std::vector<std::pair<int32_t, int32_t>> want{{95, 127}, {47, 63}, {23, 31}, {11, 15}, {5, 7}};
  EXPECT_EQ(planes, want);
  EXPECT_EQ(x.channels, 256);
  const Tensor y = model.head().forward(x, run);
  EXPECT_EQ(y.values.rows(), 1);
  EXPECT_EQ(y.values.cols(), 385);
}

TEST(Models, GivenTooSmallPlane_WhenConfigured_ThenClearError) {
  ModelConfig c = tiny_config();
  c.rows = 40;
  try {
    SparseVgg model(c);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("row plane"), std::string::npos) << e.what();
  }
}

TEST(Models, GivenEventsLikeArrays_WhenMakeInput_ThenSparseTensorOrClearErrors) {
  struct EventsSite {
    int32_t batch, row, col;
  };
  const std::vector<EventsSite> sites{{0, 1, 2}, {1, 0, 0}};
  const std::vector<float> features{1, 2, 3, 4};
  const Tensor t = make_input_from<EventsSite>(5, 6, 2, sites, features);
  ASSERT_TRUE(t.is_sparse());
  EXPECT_EQ(t.channels, 2);
  EXPECT_EQ(t.values(1, 0), 3.0F);
  EXPECT_EQ(t.sites->sites()[0], (Site{0, 1, 2}));
  const std::vector<float> three{1, 2, 3};
  EXPECT_THROW(make_input_from<EventsSite>(5, 6, 2, sites, three), std::invalid_argument);
  const std::vector<EventsSite> unsorted{{1, 0, 0}, {0, 1, 2}};
  EXPECT_THROW(make_input_from<EventsSite>(5, 6, 2, unsorted, features), std::invalid_argument);
}

TEST(Models, GivenTwoLanes_WhenOneLaneIsReset_ThenItsOutputEqualsAFreshSequenceAndTheOtherKeepsState) {
  Random rng(301);
  RecurrentDetector model(tiny_config());
  model.initialize(7);
  const Tensor x1 = testing::random_sparse(rng, 2, 63, 95, 2, 0.05);
  const Tensor x2 = testing::random_sparse(rng, 2, 63, 95, 2, 0.05);
  RunOptions run;  // eval mode: batch norm uses running statistics, so lanes are independent
  RecurrentState state;
  model.forward(x1, state, run);
  const Tensor carried = model.forward(x2, state, run);
  RecurrentState s2;
  model.forward(x1, s2, run);
  s2.reset_lane(1);
  const Tensor mixed = model.forward(x2, s2, run);
  RecurrentState fresh;
  const Tensor first = model.forward(x2, fresh, run);
  for (Eigen::Index j = 0; j < mixed.values.cols(); ++j) {
    EXPECT_EQ(mixed.values(0, j), carried.values(0, j));
    EXPECT_EQ(mixed.values(1, j), first.values(1, j));
  }
  EXPECT_NE(carried.values.row(1), first.values.row(1));
  EXPECT_THROW(s2.reset_lane(2), std::out_of_range);
}

TEST(Models, GivenTrainedSparseVgg_WhenCarriedOver_ThenRecurrentDetectorHasItsBackboneAndHead) {
  SparseVgg vgg(tiny_config());
  vgg.initialize(11);
  RecurrentDetector det(tiny_config());
  det.initialize(12);
  const Matrix gru_before = det.gru().update_gate().weight();
  carry_over_weights(vgg, det);
  std::map<std::string, Matrix> after;
  for (Parameter& p : det.parameters()) after[p.name] = *p.value;
  int copied = 0;
  for (Parameter& p : vgg.parameters()) {
    ASSERT_TRUE(after.count(p.name)) << p.name;
    EXPECT_EQ(after[p.name], *p.value) << p.name;
    ++copied;
  }
  EXPECT_EQ(copied, static_cast<int>(vgg.parameters().size()));
  EXPECT_EQ(det.gru().update_gate().weight(), gru_before);
  ModelConfig other = tiny_config();
  other.hidden_features = 7;
  RecurrentDetector mismatched(other);
  try {
    carry_over_weights(vgg, mismatched);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("head.fc1.weight"), std::string::npos) << e.what();
  }
}

TEST(Models, GivenSameSeedAndInput_WhenRunOnOneAndTwoThreads_ThenBitIdenticalOutputsAndGradients) {
  Random rng(302);
  const Tensor x = testing::random_sparse(rng, 2, 63, 95, 2, 0.1);
  const auto run_once = [&](ThreadPool* pool) {
    RecurrentDetector model(tiny_config());
    model.initialize(5);
    RunOptions run;
    run.training = run.record = true;
    run.pool = pool;
    RecurrentState state;
    std::vector<Tensor> outs{model.forward(x, state, run), model.forward(x, state, run)};
    std::vector<Tensor> grads;
    for (const Tensor& o : outs) grads.push_back(make_dense(Matrix::Ones(o.values.rows(), o.values.cols()), o.channels, 1, 1));
    model.backward(grads, run);
    std::vector<Matrix> result{outs[1].values};
    for (Parameter& p : model.parameters()) result.push_back(*p.grad);
    return result;
  };
  ThreadPool two(2);
  const auto a = run_once(nullptr);
  const auto b = run_once(&two);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i], b[i]) << "tensor " << i;
}

// A frozen backbone's features fed to forward_features() give the step forward() gives from the
// window, and backward() from those steps stops at the features: the GRU and head gradients are
// the full path's, the backbone gets none, and the returned gradient is the features' own.
TEST(Models, GivenBackboneFeatures_WhenForwardFeaturesAndBackward_ThenTheFullPathsGruAndHeadGradients) {
  Random rng(303);
  const Tensor x1 = testing::random_sparse(rng, 2, 63, 95, 2, 0.1);
  const Tensor x2 = testing::random_sparse(rng, 2, 63, 95, 2, 0.1);
  RunOptions eval;
  RunOptions record;
  record.record = true;  // eval-mode batch norm (a frozen backbone), steps saved for backward
  const auto ones = [](const Tensor& o) {
    return make_dense(Matrix::Ones(o.values.rows(), o.values.cols()), o.channels, 1, 1);
  };
  RecurrentDetector full(tiny_config());
  full.initialize(8);
  RecurrentState s_full;
  const std::vector<Tensor> out_full{full.forward(x1, s_full, record), full.forward(x2, s_full, record)};
  full.backward({ones(out_full[0]), ones(out_full[1])}, record);

  RecurrentDetector cut(tiny_config());
  cut.initialize(8);
  const Tensor f1 = cut.backbone().forward(x1, eval);
  const Tensor f2 = cut.backbone().forward(x2, eval);
  RecurrentState s_cut;
  const std::vector<Tensor> out_cut{cut.forward_features(f1, s_cut, record), cut.forward_features(f2, s_cut, record)};
  EXPECT_EQ(out_cut[1].values, out_full[1].values);
  const std::vector<Tensor> grad_features = cut.backward({ones(out_cut[0]), ones(out_cut[1])}, record);
  ASSERT_EQ(grad_features.size(), 2U);
  EXPECT_EQ(grad_features[1].sites, f2.sites);
  EXPECT_EQ(grad_features[1].values.cols(), tiny_config().reduce_channels);
  EXPECT_GT(grad_features[1].values.cwiseAbs().maxCoeff(), 0.0F);

  std::vector<Parameter> a = full.parameters();
  std::vector<Parameter> b = cut.parameters();
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    const bool backbone = a[i].name.rfind("block", 0) == 0 || a[i].name.rfind("reduce", 0) == 0;
    if (backbone) {
      EXPECT_GT(a[i].grad->cwiseAbs().maxCoeff(), 0.0F) << a[i].name;
      EXPECT_EQ(b[i].grad->cwiseAbs().maxCoeff(), 0.0F) << b[i].name;
    } else {
      EXPECT_EQ(*a[i].grad, *b[i].grad) << a[i].name;
    }
  }
  // Features of the wrong width, and the two kinds of steps in one recording, are errors.
  RecurrentState s_bad;
  EXPECT_THROW(cut.forward_features(x1, s_bad, eval), std::invalid_argument);
  cut.forward_features(f1, s_bad, record);
  EXPECT_THROW(cut.forward(x1, s_bad, record), std::logic_error);
  cut.clear_saved();
}

TEST(Models, GivenDenseVggTiny_WhenForwardAndBackward_ThenShapesAndNonZeroGradients) {
  ModelConfig c = tiny_config();
  c.reduce_channels = 8;
  DenseVgg model(c);
  model.initialize(3);
  Random rng(303);
  const Matrix x = testing::random_matrix(rng, 2, 2 * 63 * 95);
  RunOptions run;
  run.training = run.record = true;
  const Tensor y = model.forward(make_dense(x, 2, 63, 95), run);
  ASSERT_EQ(y.values.cols(), 22);
  model.backward(make_dense(Matrix::Ones(2, 22), 22, 1, 1), run);
  for (Parameter& p : model.parameters()) EXPECT_GT(p.grad->cwiseAbs().maxCoeff(), 0.0F) << p.name;
  EXPECT_THROW(model.forward(make_dense(x, 2, 95, 63), run), std::invalid_argument);
}

}  // namespace
}  // namespace evrace::nn
