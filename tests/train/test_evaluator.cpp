// Evaluation over recordings, the reference-compatible mode and the reports (evaluator.hpp,
// reports.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "evrace/train/reports.hpp"
#include "synthetic_dataset.hpp"

namespace evrace::train {
namespace {

namespace fs = std::filesystem;

struct EvalFixture : ::testing::Test {
  static void SetUpTestSuite() {
    dir = new fs::path(testing::fresh_temp_dir("eval_data"));
    testing::SyntheticOptions o;
    o.duration_us = 30'000;
    testing::write_synthetic_recording(*dir, "a_100light", o);
    o.seed = 2;
    o.with_gate = false;  // noise only: no truth box in any window
    testing::write_synthetic_recording(*dir, "b_50light", o);
  }
  static void TearDownTestSuite() { delete dir; }
  static EvalOptions options(bool reference) {
    EvalOptions e;
    e.windows.window_events = 2'000;
    e.confidence_threshold = 0.0;  // an untrained network: keep every box so FPs exist
    e.reference_compatible = reference;
    return e;
  }
  static fs::path* dir;
};
fs::path* EvalFixture::dir = nullptr;

TEST_F(EvalFixture, GivenWindowsWithoutTruth_WhenScoredByDefault_ThenTheirFalsePositivesCount) {
  DetectorModel m("recurrent_detector", model_preset("tiny"));
  m.model().initialize(3);
  const EvalReport r = evaluate(m, scan_recordings(*dir), options(false), nullptr, "m");
  ASSERT_EQ(r.recordings.size(), 2u);
  EXPECT_EQ(r.recordings[0].windows, 3);
  EXPECT_EQ(r.recordings[0].result.truth_boxes, 3);
  EXPECT_EQ(r.recordings[1].result.truth_boxes, 0);
  EXPECT_EQ(r.recordings[1].scored_windows, 3);
  EXPECT_GT(r.recordings[1].result.false_positives, 0);
  EXPECT_TRUE(std::isnan(r.recordings[1].result.ap));
  EXPECT_EQ(r.overall.false_positives,
            r.recordings[0].result.false_positives + r.recordings[1].result.false_positives);
  EXPECT_EQ(r.per_light.at("100%").truth_boxes, 3);
  EXPECT_EQ(r.per_light.at("50%").truth_boxes, 0);
  // The mean of per-recording APs covers the recordings with truth only.
  EXPECT_DOUBLE_EQ(r.mean_recording_ap, r.recordings[0].result.ap);
}

TEST_F(EvalFixture, GivenReferenceCompatibleMode_WhenScored_ThenWindowsWithoutTruthAreSkipped) {
  DetectorModel m("recurrent_detector", model_preset("tiny"));
  m.model().initialize(3);
  const EvalReport r = evaluate(m, scan_recordings(*dir), options(true), nullptr, "m");
  EXPECT_EQ(r.recordings[1].windows, 3);  // the state still advances through them
  EXPECT_EQ(r.recordings[1].scored_windows, 0);
  EXPECT_EQ(r.recordings[1].result.false_positives, 0);
  EXPECT_EQ(r.recordings[0].scored_windows, 3);
}

DetectorModel tiny_recurrent() {
  DetectorModel m("recurrent_detector", model_preset("tiny"));
  m.model().initialize(3);
  return m;
}

TEST_F(EvalFixture, GivenRecordingsSideBySide_WhenEvaluated_ThenTheReportIsTheSequentialOneBitForBit) {
  const auto recs = scan_recordings(*dir);
  DetectorModel m = tiny_recurrent();
  const std::string sequential = report_json({evaluate(m, recs, options(false), nullptr, "m")}, options(false));
  for (const int threads : {1, 2, 3}) {
    uint64_t last = 0;
    int calls = 0;
    const EvalReport r = evaluate_parallel(tiny_recurrent, recs, options(false), threads, "m", [&](uint64_t done) {
      EXPECT_EQ(done, last + 1);  // one call at a time, counting up
      last = done;
      ++calls;
    });
    EXPECT_EQ(report_json({r}, options(false)), sequential) << threads << " threads";
    EXPECT_EQ(calls, r.windows);
  }
  EXPECT_EQ(evaluation_workers(2, 12), 2);
  EXPECT_EQ(evaluation_workers(3, 2), 2);
  EXPECT_EQ(evaluation_workers(4, 0), 1);
}

TEST(EvaluateParallel, GivenATruncatedRecording_WhenEvaluated_ThenTheWorkersErrorNamesTheFile) {
  const fs::path dir = testing::fresh_temp_dir("eval_truncated");
  testing::SyntheticOptions o;
  o.duration_us = 30'000;
  testing::write_synthetic_recording(dir, "a_100light", o);
  testing::write_synthetic_recording(dir, "b_100light", o);
  const fs::path dat = dir / "b_100light_td.dat";
  fs::resize_file(dat, fs::file_size(dat) - 3);
  EvalOptions e;
  e.windows.window_events = 2'000;
  std::string err;
  try {
    evaluate_parallel(tiny_recurrent, scan_recordings(dir), e, 2, "m");
  } catch (const std::exception& x) {
    err = x.what();
  }
  EXPECT_NE(err.find("b_100light_td.dat"), std::string::npos) << err;
}

TEST(DecodeRanked, GivenReferenceMode_WhenDecoded_ThenTheRankIsTheClassLogitOfTheSameBox) {
  const nn::YoloGeometry g;
  std::vector<float> out(static_cast<size_t>(g.outputs()), -10.0f);
  auto set_cell = [&](int r, int c, float conf, float cls) {
    float* cell = out.data() + (r * g.grid_cols + c) * 11;
    cell[0] = cell[2] = 0.5f;
    cell[4] = cell[6] = 0.2f;
    cell[8] = conf;
    cell[10] = cls;
  };
  set_cell(0, 0, 3.0f, -1.0f);  // confident, low class logit
  set_cell(4, 6, 1.0f, 2.0f);   // less confident, high class logit
  EvalOptions e;
  std::vector<double> ranks;
  const auto d = decode_ranked(out.data(), g, e, ranks);
  ASSERT_EQ(d.size(), 2u);
  EXPECT_GT(ranks[0], ranks[1]);  // by confidence: cell (0,0) first
  e.reference_compatible = true;
  const auto ref = decode_ranked(out.data(), g, e, ranks);
  ASSERT_EQ(ref.size(), 2u);
  for (size_t i = 0; i < ref.size(); ++i) {
    EXPECT_FLOAT_EQ(static_cast<float>(ranks[i]), ref[i].box.row < 50 ? -1.0f : 2.0f);
  }
}

TEST_F(EvalFixture, GivenTwoModels_WhenReported_ThenTablesAndJsonCarryEveryModelAndLightLevel) {
  DetectorModel a("recurrent_detector", model_preset("tiny"));
  a.model().initialize(3);
  DetectorModel b("sparse_vgg", model_preset("tiny"));
  b.model().initialize(4);
  const auto recs = scan_recordings(*dir);
  const std::vector<EvalReport> reports{evaluate(a, recs, options(false), nullptr, "rnn"),
                                        evaluate(b, recs, options(false), nullptr, "vgg")};
  const std::string t1 = table_one(reports);
  EXPECT_NE(t1.find("100%"), std::string::npos);
  EXPECT_NE(t1.find("50%"), std::string::npos);
  EXPECT_NE(t1.find("vgg"), std::string::npos);
  const std::string t2 = table_two(reports);
  EXPECT_NE(t2.find("rnn"), std::string::npos);
  const auto j = nlohmann::json::parse(report_json(reports, options(false)));
  ASSERT_EQ(j["models"].size(), 2u);
  EXPECT_EQ(j["models"][1]["overall"]["fp"].get<int64_t>(), reports[1].overall.false_positives);
  EXPECT_TRUE(j["models"][0]["recordings"][1]["ap"].is_null());  // no truth: null, not NaN
  // The size bins split the overall counts.
  for (size_t k = 0; k < reports.size(); ++k) {
    int64_t truth = 0, matched = 0, detections = 0, tp = 0;
    for (const auto& bin : j["models"][k]["by_size"]) {
      truth += bin["truth_boxes"].get<int64_t>();
      matched += bin["truth_matched"].get<int64_t>();
      detections += bin["detections"].get<int64_t>();
      tp += bin["true_positives"].get<int64_t>();
    }
    EXPECT_EQ(truth, reports[k].overall.truth_boxes);
    EXPECT_EQ(matched, reports[k].overall.true_positives);
    EXPECT_EQ(tp, reports[k].overall.true_positives);
    EXPECT_EQ(detections, reports[k].overall.true_positives + reports[k].overall.false_positives);
  }
  EXPECT_GT(reports[0].overall.true_positives + reports[0].overall.false_positives, 0);
  EXPECT_NE(size_table(reports, 0.3).find("96-128"), std::string::npos);
  const fs::path png = *dir / "pr.png";
  write_pr_curves(png, reports);
  EXPECT_GT(fs::file_size(png), 1000u);
  const fs::path sizes_png = *dir / "sizes.png";
  write_size_curves(sizes_png, reports, 0.3);
  EXPECT_GT(fs::file_size(sizes_png), 1000u);
}

}  // namespace
}  // namespace evrace::train
