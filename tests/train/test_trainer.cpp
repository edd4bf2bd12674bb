// Training runs on a small synthetic data set: determinism, exact resume, stage rules and errors
// (trainer.hpp, checkpoint.hpp).
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "evrace/nn/model_file.hpp"
#include "evrace/train/lane_model.hpp"
#include "evrace/train/trainer.hpp"
#include "synthetic_dataset.hpp"

namespace evrace::train {
namespace {

namespace fs = std::filesystem;

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

struct TrainerFixture : ::testing::Test {
  static void SetUpTestSuite() {
    data = new fs::path(testing::fresh_temp_dir("trainer_data"));
    testing::SyntheticOptions o;
    o.duration_us = 30'000;  // 6,000 events = 3 windows of 2,000
    testing::write_synthetic_dataset(*data, 4, 1, 0, o);
  }
  static void TearDownTestSuite() { delete data; }

  static TrainOptions tiny(Stage stage, const std::string& run) {
    TrainOptions o;
    o.stage = stage;
    o.data = *data;
    o.out = testing::fresh_temp_dir(run);
    o.config = model_preset("tiny");
    o.lanes = 3;
    o.tbptt = 2;
    o.window.window_events = 2'000;
    o.windows = 36;
    o.learning_rate = 1e-3;
    o.threads = 2;
    o.seed = 5;
    return o;
  }
  static fs::path* data;
};
fs::path* TrainerFixture::data = nullptr;

TEST(LearningRate, GivenWarmupAndSteps_WhenAsked_ThenRampsLinearlyThenStepsDown) {
  TrainOptions o;
  o.learning_rate = 1e-3;
  o.warmup_updates = 4;
  o.lr_step_updates = 10;
  o.lr_gamma = 0.5;
  EXPECT_DOUBLE_EQ(learning_rate_at(o, 0), 0.25e-3);
  EXPECT_DOUBLE_EQ(learning_rate_at(o, 1), 0.5e-3);
  EXPECT_DOUBLE_EQ(learning_rate_at(o, 3), 1e-3);
  EXPECT_DOUBLE_EQ(learning_rate_at(o, 9), 1e-3);
  EXPECT_DOUBLE_EQ(learning_rate_at(o, 10), 0.5e-3);
  EXPECT_DOUBLE_EQ(learning_rate_at(o, 25), 0.25e-3);
  o.warmup_updates = 0;
  EXPECT_DOUBLE_EQ(learning_rate_at(o, 0), 1e-3);
}

TEST(LearningRateScales, GivenPrefixes_WhenResolved_ThenTheLongestMatchDecidesAndOthersStayAtOne) {
  const std::vector<std::string> names = {"block1.conv1.weight", "gru.w_z", "head.fc1.weight", "head.fc2.weight"};
  const std::vector<double> s = learning_rate_scales({{"head", 0.5}, {"head.fc1", 0.25}, {"block", 3.0}}, names);
  EXPECT_EQ(s, (std::vector<double>{3.0, 1.0, 0.25, 0.5}));
  EXPECT_EQ(learning_rate_scales({}, names), std::vector<double>(4, 1.0));
  const std::string e = error_of([&] { learning_rate_scales({{"fc1", 2.0}}, names); });
  EXPECT_NE(e.find("'fc1'"), std::string::npos) << e;
}

TEST(LearningRateScales, GivenText_WhenParsed_ThenPrefixAndFactorOrAnErrorNamingTheText) {
  const LrScale s = parse_lr_scale("head.fc1=0.3");
  EXPECT_EQ(s.prefix, "head.fc1");
  EXPECT_DOUBLE_EQ(s.factor, 0.3);
  for (const char* bad : {"head.fc1", "=2", "gru.=", "gru.=2x", "gru.=x"}) {
    const std::string e = error_of([&] { parse_lr_scale(bad); });
    EXPECT_NE(e.find(std::string("'") + bad + "'"), std::string::npos) << bad << ": " << e;
  }
}

TEST_F(TrainerFixture, GivenLrScales_WhenTrained_ThenOnlyTheScaledLayersMoveDifferently) {
  // A scale of 1 everywhere is the run without scales, bit for bit; a scale on the head changes
  // the head but not the first update's backbone step (Adam's step is per parameter).
  TrainOptions plain = tiny(Stage::kSimVgg, "lrs_plain");
  plain.windows = plain.lanes;  // one update
  TrainOptions ones = tiny(Stage::kSimVgg, "lrs_ones");
  ones.windows = ones.lanes;
  ones.lr_scales = {{"head", 1.0}, {"block", 1.0}};
  TrainOptions head = tiny(Stage::kSimVgg, "lrs_head");
  head.windows = head.lanes;
  head.lr_scales = {{"head.fc1", 0.1}};
  run_training(plain), run_training(ones), run_training(head);
  EXPECT_EQ(slurp(plain.out / "model.evnn"), slurp(ones.out / "model.evnn"));
  LaneModel p = LaneModel::load(plain.out / "model.evnn");
  LaneModel h = LaneModel::load(head.out / "model.evnn");
  const auto a = p.model().parameters();
  const auto b = h.model().parameters();
  ASSERT_EQ(a.size(), b.size());
  for (size_t k = 0; k < a.size(); ++k) {
    if (a[k].name.rfind("head.fc1", 0) == 0) {
      EXPECT_NE(*a[k].value, *b[k].value) << a[k].name;
    } else {
      EXPECT_EQ(*a[k].value, *b[k].value) << a[k].name;
    }
  }
  TrainOptions frozen = tiny(Stage::kRealOnlyRnn, "lrs_frozen");
  frozen.freeze_backbone = true;
  frozen.lr_scales = {{"block", 2.0}};  // frozen: not trained, so it matches nothing
  const std::string e = error_of([&] { run_training(frozen); });
  EXPECT_NE(e.find("--lr-scale block=2"), std::string::npos) << e;
  TrainOptions negative = tiny(Stage::kSimVgg, "lrs_negative");
  negative.lr_scales = {{"head", -1.0}};
  EXPECT_NE(error_of([&] { run_training(negative); }).find("--lr-scale head=-1"), std::string::npos);
}

TEST_F(TrainerFixture, GivenAFinishedRun_WhenReported_ThenTheHeadActivityOfTheLastBatchIsThere) {
  const TrainResult r = run_training(tiny(Stage::kRealOnlyRnn, "head_activity"));
  EXPECT_EQ(r.head.units, model_preset("tiny").hidden_features);
  EXPECT_GE(r.head.units_firing, 0);
  EXPECT_LE(r.head.units_firing, r.head.units);
}

TEST_F(TrainerFixture, GivenANegativeWarmup_WhenTrained_ThenTheErrorNamesIt) {
  TrainOptions o = tiny(Stage::kSimVgg, "warmup_run");
  o.warmup_updates = -1;
  const std::string e = error_of([&] { run_training(o); });
  EXPECT_NE(e.find("--warmup"), std::string::npos) << e;
}

TEST_F(TrainerFixture, GivenOutputInitStd_WhenTrainingFromScratch_ThenOnlyTheOutputLayerIsDrawnSmall) {
  TrainOptions o = tiny(Stage::kSimVgg, "output_init");
  o.output_init_std = 1e-6;
  o.learning_rate = 1e-12;  // one update that moves nothing measurable
  o.windows = o.lanes;
  ASSERT_TRUE(run_training(o).finished);
  LaneModel trained = LaneModel::load(o.out / "model.evnn");
  LaneModel fresh("sparse_vgg", o.config);
  fresh.model().initialize(o.seed);
  const auto a = trained.model().parameters();
  const auto b = fresh.model().parameters();
  ASSERT_EQ(a.size(), b.size());
  for (size_t k = 0; k < a.size(); ++k) {
    const float largest = a[k].value->cwiseAbs().maxCoeff();
    if (a[k].name == "head.fc2.weight") {
      EXPECT_LT(largest, 1e-5F);
      EXPECT_GT(largest, 0.0F);
    } else {
      EXPECT_LT((*a[k].value - *b[k].value).cwiseAbs().maxCoeff(), 1e-6F) << a[k].name;
    }
  }
}

TEST_F(TrainerFixture, GivenTheSameSeed_WhenTrainedTwice_ThenLossCsvAndModelAreIdentical) {
  const TrainOptions a = tiny(Stage::kRealOnlyRnn, "det_a");
  TrainOptions b = tiny(Stage::kRealOnlyRnn, "det_b");
  b.threads = 1;  // the engine is bit-identical at any thread count
  const TrainResult ra = run_training(a);
  run_training(b);
  EXPECT_TRUE(ra.finished);
  EXPECT_EQ(ra.updates, 6);  // 36 windows / 3 lanes / 2 steps
  EXPECT_EQ(slurp(a.out / "loss.csv"), slurp(b.out / "loss.csv"));
  EXPECT_EQ(slurp(a.out / "model.evnn"), slurp(b.out / "model.evnn"));
  EXPECT_TRUE(fs::exists(a.out / "loss.png"));
  EXPECT_TRUE(fs::exists(a.out / "val.csv"));
}

// The model file is the contract: what the trained model expects is written into it.
TEST_F(TrainerFixture, GivenARun_WhenFinished_ThenModelEvnnRecordsWindowMappingSensorLabelsAndRecipe) {
  TrainOptions o = tiny(Stage::kRealOnlyRnn, "det_meta");
  o.window.labels = events::LabelPolicy::Nearest;
  o.recipe = "test recipe";
  ASSERT_TRUE(run_training(o).finished);
  const nn::ModelFileHeader h = nn::read_model_header(o.out / "model.evnn");
  EXPECT_EQ(h.format_version, nn::kModelFormatVersion);
  EXPECT_EQ(h.metadata.at("window_events"), std::to_string(o.window.window_events));
  EXPECT_EQ(h.metadata.at("plane_mapping"), "pad");
  EXPECT_EQ(h.metadata.at("sensor_width"), "240");
  EXPECT_EQ(h.metadata.at("sensor_height"), "180");
  EXPECT_EQ(h.metadata.at("label_policy"), "nearest");
  EXPECT_EQ(h.metadata.at("recipe"), "test recipe");
  EXPECT_FALSE(h.metadata.at("training_data").empty());
}

TEST_F(TrainerFixture, GivenTwoValRecordings_WhenValidatedAtTwoThreads_ThenTheSameRecordsAsOneThread) {
  // At two threads the validation scores its two recordings side by side on copies of the model;
  // at one, one after the other on the model itself. val.csv (AP, TP, FP per epoch) must agree.
  const fs::path two_val = testing::fresh_temp_dir("trainer_val_data");
  testing::SyntheticOptions so;
  so.duration_us = 30'000;
  testing::write_synthetic_dataset(two_val, 3, 2, 0, so);
  auto options = [&](int threads, const std::string& run) {
    TrainOptions o = tiny(Stage::kRealOnlyRnn, run);
    o.data = two_val;
    o.windows = 0;
    o.epochs = 2.0;
    o.threads = threads;
    return o;
  };
  const TrainOptions two = options(2, "val_two");
  const TrainOptions one = options(1, "val_one");
  const TrainResult r = run_training(two);
  run_training(one);
  ASSERT_GE(r.validation.size(), 2U);
  EXPECT_GT(r.validation.back().false_positives + r.validation.back().true_positives, 0);
  EXPECT_EQ(slurp(two.out / "val.csv"), slurp(one.out / "val.csv"));
  EXPECT_FALSE(fs::exists(two.out / "val_model.evnn.partial"));
}

TEST_F(TrainerFixture, GivenAStoppedRun_WhenResumed_ThenItEqualsTheUninterruptedRun) {
  const TrainOptions full = tiny(Stage::kRealOnlyRnn, "resume_full");
  run_training(full);
  TrainOptions part = tiny(Stage::kRealOnlyRnn, "resume_part");
  part.stop_after_updates = 3;
  const TrainResult stopped = run_training(part);
  EXPECT_FALSE(stopped.finished);
  EXPECT_EQ(stopped.updates, 3);
  EXPECT_FALSE(fs::exists(part.out / "model.evnn"));
  part.stop_after_updates = 0;
  part.resume = true;
  const TrainResult resumed = run_training(part);
  EXPECT_TRUE(resumed.finished);
  EXPECT_EQ(slurp(full.out / "loss.csv"), slurp(part.out / "loss.csv"));
  EXPECT_EQ(slurp(full.out / "model.evnn"), slurp(part.out / "model.evnn"));
}

TEST_F(TrainerFixture, GivenLrScales_WhenResumed_ThenTheSameScalesContinueExactlyAndOthersAreRefused) {
  TrainOptions full = tiny(Stage::kRealOnlyRnn, "lrs_resume_full");
  full.lr_scales = {{"gru.", 3.0}, {"head.fc1", 0.5}};
  run_training(full);
  TrainOptions part = tiny(Stage::kRealOnlyRnn, "lrs_resume_part");
  part.lr_scales = full.lr_scales;
  part.stop_after_updates = 3;
  run_training(part);
  part.stop_after_updates = 0;
  part.resume = true;
  TrainOptions other = part;
  other.lr_scales = {{"gru.", 2.0}};
  const std::string e = error_of([&] { run_training(other); });
  EXPECT_NE(e.find("lr_scales = 'gru.=3,head.fc1=0.5', this run has 'gru.=2'"), std::string::npos) << e;
  EXPECT_TRUE(run_training(part).finished);
  EXPECT_EQ(slurp(full.out / "model.evnn"), slurp(part.out / "model.evnn"));
}

// --recycle-dormant: two head units of the init model can never fire (bias -1e6); recycling gives
// them fresh weights, a stopped run resumes exactly (the counts since the last recycle are in the
// checkpoint), and another interval is refused on resume. Without it they stay dead.
TEST_F(TrainerFixture, GivenDeadHeadUnits_WhenTrainedWithRecycling_ThenTheyComeBackAndResumeIsExact) {
  const fs::path init = testing::fresh_temp_dir("recycle_init") / "init.evnn";
  {
    LaneModel m("recurrent_detector", model_preset("tiny"));
    m.model().initialize(8);
    for (const nn::Parameter& p : m.model().parameters()) {
      if (p.name == "head.fc1.bias") (*p.value)(0, 3) = (*p.value)(0, 7) = -1e6F;
    }
    nn::save_model(init, m.model());
  }
  auto bias3 = [](const fs::path& model) {
    LaneModel m = LaneModel::load(model);
    for (const nn::Parameter& p : m.model().parameters()) {
      if (p.name == "head.fc1.bias") return (*p.value)(0, 3);
    }
    return 0.0F;
  };
  TrainOptions plain = tiny(Stage::kRealOnlyRnn, "recycle_plain");
  plain.init = init;
  EXPECT_TRUE(run_training(plain).recycles.empty());
  EXPECT_EQ(bias3(plain.out / "model.evnn"), -1e6F);

  TrainOptions full = tiny(Stage::kRealOnlyRnn, "recycle_full");
  full.init = init;
  full.recycle_dormant_every = 2;  // 6 updates: recycles after updates 2 and 4
  const TrainResult r = run_training(full);
  ASSERT_EQ(r.recycles.size(), 2U);
  EXPECT_EQ(r.recycles[0].first, 2);
  EXPECT_GE(r.recycles[0].second, 2);
  EXPECT_EQ(r.recycles[1].first, 4);
  EXPECT_GT(bias3(full.out / "model.evnn"), -1.0F);

  TrainOptions part = full;
  part.out = testing::fresh_temp_dir("recycle_part");
  part.stop_after_updates = 3;  // between two recycles
  run_training(part);
  part.stop_after_updates = 0;
  part.resume = true;
  TrainOptions other = part;
  other.recycle_dormant_every = 3;
  const std::string e = error_of([&] { run_training(other); });
  EXPECT_NE(e.find("recycle_dormant_every = 2, this run has 3"), std::string::npos) << e;
  const TrainResult resumed = run_training(part);
  EXPECT_EQ(resumed.recycles, r.recycles);
  EXPECT_EQ(slurp(full.out / "model.evnn"), slurp(part.out / "model.evnn"));
}

TEST_F(TrainerFixture, GivenAnInterrupt_WhenTraining_ThenItStopsWithACheckpointAndResumesExactly) {
  const TrainOptions full = tiny(Stage::kSimVgg, "interrupt_full");
  run_training(full);
  TrainOptions part = tiny(Stage::kSimVgg, "interrupt_part");
  int asked = 0;
  part.interrupted = [&asked] { return ++asked > 2; };  // Ctrl-C during the third update
  const TrainResult stopped = run_training(part);
  EXPECT_FALSE(stopped.finished);
  EXPECT_EQ(stopped.updates, 2);
  EXPECT_TRUE(fs::exists(part.out / "checkpoint"));
  EXPECT_FALSE(fs::exists(part.out / "model.evnn"));
  part.interrupted = nullptr;
  part.resume = true;
  EXPECT_TRUE(run_training(part).finished);
  EXPECT_EQ(slurp(full.out / "model.evnn"), slurp(part.out / "model.evnn"));
}

TEST_F(TrainerFixture, GivenACheckpointOfAnotherSeed_WhenResumed_ThenTheErrorNamesTheKey) {
  TrainOptions o = tiny(Stage::kSimVgg, "resume_mismatch");
  o.windows = 6;
  run_training(o);
  o.resume = true;
  o.seed = 6;
  const std::string err = error_of([&] { run_training(o); });
  EXPECT_NE(err.find("seed"), std::string::npos) << err;
  o.seed = 5;
  o.config.hidden_features = 32;
  EXPECT_NE(error_of([&] { run_training(o); }).find("config"), std::string::npos);
  o.resume = false;
  EXPECT_NE(error_of([&] { run_training(o); }).find("--resume"), std::string::npos);
}

TEST_F(TrainerFixture, GivenAStageThatNeedsInit_WhenStartedWithoutOne_ThenTheErrorSaysSo) {
  const std::string err = error_of([&] { run_training(tiny(Stage::kRealVgg, "noinit")); });
  EXPECT_NE(err.find("--init"), std::string::npos) << err;
  TrainOptions freeze = tiny(Stage::kSimVgg, "freeze_vgg");
  freeze.freeze_backbone = true;
  EXPECT_NE(error_of([&] { run_training(freeze); }).find("--freeze-backbone"), std::string::npos);
}

TEST_F(TrainerFixture, GivenTheStages_WhenChained_ThenWeightsCarryOverAndAFrozenBackboneStaysPut) {
  TrainOptions s1 = tiny(Stage::kSimVgg, "chain_sim");
  s1.windows = 6;
  run_training(s1);
  TrainOptions s2 = tiny(Stage::kRealVgg, "chain_real");
  s2.windows = 6;
  s2.init = s1.out;  // a run folder: its model.evnn
  run_training(s2);
  // Stage 3 with an init of the wrong architecture: a recurrent model instead of the VGG.
  TrainOptions src = tiny(Stage::kRealOnlyRnn, "chain_rnn_src");
  src.windows = 6;
  run_training(src);
  TrainOptions wrong = tiny(Stage::kRnnTransfer, "chain_wrong");
  wrong.init = src.out;
  wrong.windows = 6;
  EXPECT_NE(error_of([&] { run_training(wrong); }).find("architecture"), std::string::npos);

  TrainOptions s3 = tiny(Stage::kRnnTransfer, "chain_rnn");
  s3.windows = 12;
  s3.init = s2.out / "model.evnn";
  s3.freeze_backbone = true;
  const TrainResult r3 = run_training(s3);
  EXPECT_EQ(r3.architecture, "recurrent_detector");
  LaneModel before = LaneModel::load(s2.out / "model.evnn");
  LaneModel after = LaneModel::load(s3.out / "model.evnn");
  auto find = [](nn::Model& m, const std::string& name) {
    for (const nn::Parameter& p : m.parameters())
      if (p.name == name) return *p.value;
    return nn::Matrix();
  };
  EXPECT_TRUE(find(before.model(), "block1.conv1.weight") == find(after.model(), "block1.conv1.weight"));
  EXPECT_FALSE(find(before.model(), "head.fc2.weight") == find(after.model(), "head.fc2.weight"));
}

// --freeze-backbone: the backbone (weights and batch-norm statistics) stays as it was, the
// features are computed once per window with progress, and a stopped run resumes exactly (the
// cache is rebuilt from single windows, so it holds the same bits).
TEST_F(TrainerFixture, GivenAFrozenBackbone_WhenTrainedAndResumed_ThenTheBackboneStaysAndResumeIsExact) {
  TrainOptions src = tiny(Stage::kRealOnlyRnn, "frozen_src");
  src.windows = 6;
  run_training(src);
  auto frozen = [&](const std::string& run) {
    TrainOptions o = tiny(Stage::kRealOnlyRnn, run);
    o.init = src.out;
    o.freeze_backbone = true;
    return o;
  };
  TrainOptions full = frozen("frozen_full");
  uint64_t calls = 0;
  uint64_t last_done = 0;
  uint64_t last_total = 0;
  full.caching_progress = [&](uint64_t done, uint64_t total) {
    ++calls;
    last_done = done;
    last_total = total;
  };
  const TrainResult r = run_training(full);
  EXPECT_TRUE(r.finished);
  EXPECT_EQ(last_total, 12U);  // 4 training recordings x 3 windows
  EXPECT_EQ(last_done, last_total);
  EXPECT_EQ(calls, 4U);  // one chunk per recording

  LaneModel before = LaneModel::load(src.out / "model.evnn");
  LaneModel after = LaneModel::load(full.out / "model.evnn");
  const auto pa = before.model().parameters();
  const auto pb = after.model().parameters();
  int backbone = 0;
  int moved = 0;
  for (size_t k = 0; k < pa.size(); ++k) {
    const bool in_backbone = pa[k].name.rfind("block", 0) == 0 || pa[k].name.rfind("reduce.", 0) == 0;
    if (in_backbone) {
      ++backbone;
      EXPECT_EQ(*pa[k].value, *pb[k].value) << pa[k].name;
    } else if (*pa[k].value != *pb[k].value) {
      ++moved;
    }
  }
  EXPECT_GT(backbone, 0);
  EXPECT_GT(moved, 0);  // the GRU and the head did train
  const auto ba = before.model().buffers();
  const auto bb = after.model().buffers();
  ASSERT_EQ(ba.size(), bb.size());
  for (size_t k = 0; k < ba.size(); ++k) EXPECT_EQ(*ba[k].value, *bb[k].value) << ba[k].name;

  TrainOptions part = frozen("frozen_part");
  part.stop_after_updates = 2;
  EXPECT_FALSE(run_training(part).finished);
  part.stop_after_updates = 0;
  part.resume = true;
  EXPECT_TRUE(run_training(part).finished);
  EXPECT_EQ(slurp(full.out / "loss.csv"), slurp(part.out / "loss.csv"));
  EXPECT_EQ(slurp(full.out / "model.evnn"), slurp(part.out / "model.evnn"));
}

TEST_F(TrainerFixture, GivenAFolderWithoutRecordings_WhenTrained_ThenTheErrorNamesIt) {
  TrainOptions o = tiny(Stage::kSimVgg, "empty_data");
  o.data = testing::fresh_temp_dir("empty_data_in");
  EXPECT_NE(error_of([&] { run_training(o); }).find(o.data.string()), std::string::npos);
}

}  // namespace
}  // namespace evrace::train
