// Evaluation over recordings, the reference-compatible mode and the reports (evaluator.hpp,
// reports.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>

#include "evrace/detector/window_inference.hpp"
#include "evrace/events/boxes.hpp"

#include "evrace/nn/architecture_registry.hpp"
#include "evrace/train/lane_model.hpp"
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

EvalOptions options_for_clipping() {
  EvalOptions e;
  e.windows.window_events = 2'000;
  return e;
}

std::unique_ptr<detector::DetectorModel> tiny(const std::string& architecture = "recurrent_detector",
                                              uint64_t seed = 3, int threads = 1) {
  std::unique_ptr<nn::WindowNetwork> n = nn::make_window_network(architecture, model_preset("tiny"));
  n->initialize(seed);
  return std::make_unique<detector::DetectorModel>(std::move(n), threads, architecture);
}

TEST_F(EvalFixture, GivenWindowsWithoutTruth_WhenScoredByDefault_ThenTheirFalsePositivesCount) {
  const EvalReport r = evaluate(*tiny(), scan_recordings(*dir), options(false), "m");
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
  const EvalReport r = evaluate(*tiny(), scan_recordings(*dir), options(true), "m");
  EXPECT_EQ(r.recordings[1].windows, 3);  // the state still advances through them
  EXPECT_EQ(r.recordings[1].scored_windows, 0);
  EXPECT_EQ(r.recordings[1].result.false_positives, 0);
  EXPECT_EQ(r.recordings[0].scored_windows, 3);
}

std::unique_ptr<detector::DetectorModel> tiny_recurrent(int threads) { return tiny("recurrent_detector", 3, threads); }

TEST_F(EvalFixture, GivenRecordingsSideBySide_WhenEvaluated_ThenTheReportIsTheSequentialOneBitForBit) {
  const auto recs = scan_recordings(*dir);
  const std::string sequential = report_json({evaluate(*tiny(), recs, options(false), "m")}, options(false));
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

// A network with fixed outputs: the same boxes for every window, to test the scoring itself. It
// is also a new architecture written in one file, run by the detector and the evaluator
// through nn::WindowNetwork without any change there.
class FixedOutputNetwork : public nn::WindowNetwork {
 public:
  explicit FixedOutputNetwork(std::vector<float> outputs) : outputs_(std::move(outputs)) {}
  std::string architecture() const override { return "fixed_output"; }
  const nn::ModelConfig& config() const override { return config_; }
  std::vector<nn::Parameter> parameters() override { return {}; }
  std::vector<nn::Buffer> buffers() override { return {}; }
  void initialize(uint64_t) override {}
  void clear_saved() override {}
  nn::Tensor forward(const nn::Tensor& input, nn::RecurrentState&, const nn::RunOptions&) override {
    nn::Matrix m(input.batch_size(), static_cast<Eigen::Index>(outputs_.size()));
    for (Eigen::Index r = 0; r < m.rows(); ++r)
      for (Eigen::Index c = 0; c < m.cols(); ++c) m(r, c) = outputs_[static_cast<size_t>(c)];
    return nn::make_dense(std::move(m), static_cast<int32_t>(outputs_.size()), 1, 1);
  }
  std::vector<nn::Tensor> backward(const std::vector<nn::Tensor>&, const nn::RunOptions&) override { return {}; }
  nn::Tensor head_input(const nn::Tensor& input, const nn::RecurrentState&, const nn::RunOptions&) override {
    return input;
  }
  bool stateful() const override { return false; }
  nn::Sequential& backbone() override { return empty_; }
  nn::Sequential& head() override { return empty_; }

 private:
  nn::ModelConfig config_;
  std::vector<float> outputs_;
  nn::Sequential empty_;
};

// Outputs with one confident box in cell (r, c), predictor 0, given in plane pixels by its
// centre and size, and a class logit.
void set_box(std::vector<float>& out, const nn::YoloGeometry& g, int r, int c, double centre_row, double centre_col,
             double height, double width, float confidence_logit, float class_logit) {
  float* cell = out.data() + (r * g.grid_cols + c) * 11;
  cell[0] = static_cast<float>((centre_row - r * g.cell_height()) / g.cell_height());
  cell[2] = static_cast<float>((centre_col - c * g.cell_width()) / g.cell_width());
  cell[4] = static_cast<float>(std::sqrt(height / g.plane_rows));
  cell[6] = static_cast<float>(std::sqrt(width / g.plane_cols));
  cell[8] = confidence_logit;
  cell[10] = class_logit;
}

// Issue 19's second defect: a detection reaching into the padding lost IoU against the truth,
// which the sensor bounds. The evaluator now scores the detector's boxes, clipped to the sensor.
TEST(Evaluate, GivenADetectionReachingIntoThePadding_WhenScored_ThenItIsClippedToTheSensorAndMatches) {
  const fs::path dir = testing::fresh_temp_dir("eval_clipped");
  testing::SyntheticOptions o;
  o.duration_us = 30'000;
  testing::write_synthetic_recording(dir, "a_100light", o);
  // A narrow gate at the sensor's left edge in every tick: x 0-6, y 50-70 (sensor pixels).
  std::vector<events::Box> truth;
  for (uint64_t t = 0; t <= 30'000; t += 5'000) {
    events::Box b;
    b.t_us = t;
    b.x = 0;
    b.y = 50;
    b.w = 6;
    b.h = 20;
    b.track_id = 1;
    truth.push_back(b);
  }
  events::write_boxes(dir / "a_100light_bbox.npy", truth);
  // The network's box: plane columns 0-13, rows 55-75. The pad mapping puts the sensor at
  // column 7 and row 5, so in sensor pixels it is x -7..6, y 50..70: IoU 6/13 = 0.46 unclipped,
  // 1.0 clipped to the sensor.
  const nn::YoloGeometry g;
  std::vector<float> out(static_cast<size_t>(g.outputs()), -10.0f);
  set_box(out, g, 1, 0, 65, 6.5, 20, 13, 4.0f, 0.0f);
  detector::DetectorModel model(std::make_unique<FixedOutputNetwork>(out), 1, "fixed");
  const EvalReport r = evaluate(model, scan_recordings(dir), options_for_clipping(), "fixed");
  ASSERT_EQ(r.windows, 3);
  EXPECT_EQ(r.overall.true_positives, 3);
  EXPECT_EQ(r.overall.false_positives, 0);
  EXPECT_DOUBLE_EQ(r.overall.ap, 1.0);
}

TEST(Evaluate, GivenReferenceMode_WhenRanked_ThenByTheClassLogitOfTheSameBox) {
  const nn::YoloGeometry g;
  std::vector<float> out(static_cast<size_t>(g.outputs()), -10.0f);
  set_box(out, g, 0, 0, 19, 18, 20, 20, 3.0f, -1.0f);    // confident, low class logit
  set_box(out, g, 4, 6, 172, 236, 20, 20, 1.0f, 2.0f);   // less confident, high class logit
  detector::DetectorModel model(std::make_unique<FixedOutputNetwork>(out), 1, "fixed");
  detector::WindowInference inference(model, events::PlaneMapping::Mode::Pad, {0.3, 0.1});
  detector::WindowJob job;
  job.sensor = {240, 180};
  job.events = {{0, 10, 10, 1}, {1000, 20, 20, 0}};
  const detector::WindowResult res = inference.run(job);
  ASSERT_EQ(res.detections.size(), 2u);
  EXPECT_GT(res.detections[0].score, res.detections[1].score);
  EXPECT_FLOAT_EQ(res.detections[0].class_logit, -1.0f);
  EXPECT_FLOAT_EQ(res.detections[1].class_logit, 2.0f);
}

TEST_F(EvalFixture, GivenTwoModels_WhenReported_ThenTablesAndJsonCarryEveryModelAndLightLevel) {
  const auto recs = scan_recordings(*dir);
  const std::vector<EvalReport> reports{evaluate(*tiny("recurrent_detector", 3), recs, options(false), "rnn"),
                                        evaluate(*tiny("sparse_vgg", 4), recs, options(false), "vgg")};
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
