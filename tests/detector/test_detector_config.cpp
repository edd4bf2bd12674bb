// Parameters: defaults, the shipped params/detector.yaml, bad values and unknown keys named,
// the model path resolution, the shipped model and the message when it is missing.
#include <gtest/gtest.h>

#include "evrace/core/params.hpp"
#include "evrace/detector/detector_config.hpp"
#include "evrace/detector/detector_model.hpp"
#include "evrace/nn/half_weights.hpp"

namespace evrace::detector {
namespace {

std::string error_of(const std::vector<std::string>& overrides) {
  try {
    load_detector_config("", overrides);
  } catch (const core::ParamError& e) {
    return e.what();
  }
  return "";
}

TEST(DetectorConfig, GivenShippedParamsFile_WhenLoaded_ThenEqualsTheBuiltInDefaults) {
  const DetectorConfig f = load_detector_config(EVRACE_SOURCE_DIR "/params/detector.yaml", {});
  const DetectorConfig d;
  EXPECT_EQ(f.model, d.model);
  EXPECT_EQ(f.window_events, 10'000u);
  EXPECT_EQ(f.window_events, d.window_events);
  EXPECT_EQ(f.plane_mode, d.plane_mode);
  EXPECT_EQ(f.confidence_threshold, 0.6);
  EXPECT_EQ(f.offline_confidence_threshold, 0.3);
  EXPECT_EQ(f.nms_iou, 0.3);
  EXPECT_EQ(f.nms_iou, d.nms_iou);
  EXPECT_EQ(f.threads, d.threads);
  EXPECT_EQ(f.max_gap_ms, d.max_gap_ms);
  EXPECT_EQ(f.reset_on_drop, d.reset_on_drop);
  EXPECT_EQ(f.window_queue, "latest");
  EXPECT_EQ(f.window_queue, d.window_queue);
  EXPECT_EQ(f.input_topic, d.input_topic);
  EXPECT_EQ(f.output_topic, d.output_topic);
  EXPECT_EQ(f.diagnostics_period_s, d.diagnostics_period_s);
}

TEST(DetectorConfig, GivenOverrides_WhenLoaded_ThenApplied) {
  const DetectorConfig c =
      load_detector_config("", {"plane_mode:=resize", "threads:=3", "window_events:=5000"});
  EXPECT_EQ(c.mapping_mode(), events::PlaneMapping::Mode::NearestResize);
  EXPECT_EQ(c.threads, 3);
  EXPECT_EQ(c.window_events, 5000u);
}

TEST(DetectorConfig, GivenOutOfRangeWindow_WhenLoaded_ThenErrorNamesKeyAndValue) {
  const std::string e = error_of({"window_events:=0"});
  EXPECT_NE(e.find("window_events"), std::string::npos) << e;
  EXPECT_NE(e.find("0"), std::string::npos) << e;
}

TEST(DetectorConfig, GivenUnknownPlaneMode_WhenLoaded_ThenErrorNamesKeyAndValue) {
  const std::string e = error_of({"plane_mode:=stretch"});
  EXPECT_NE(e.find("plane_mode"), std::string::npos) << e;
  EXPECT_NE(e.find("stretch"), std::string::npos) << e;
}

TEST(DetectorConfig, GivenTypo_WhenLoaded_ThenUnknownKeyError) {
  const std::string e = error_of({"windw_events:=10"});
  EXPECT_NE(e.find("windw_events"), std::string::npos) << e;
}

TEST(DetectorConfig, GivenThresholdAboveOne_WhenLoaded_ThenError) {
  EXPECT_NE(error_of({"confidence_threshold:=1.5"}).find("confidence_threshold"), std::string::npos);
}

TEST(ResolveModelPath, GivenDefaultModelMissingFromTheTree_WhenResolved_ThenMessageSaysWhereItShipsAndHowToPassOne) {
  const auto empty_tree = std::filesystem::temp_directory_path() / "evrace_no_source_tree";
  try {
    resolve_model_path(DetectorConfig{}.model, empty_tree);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("models/gate_detector.evnn"), std::string::npos) << m;
    EXPECT_NE(m.find("ships in the source tree"), std::string::npos) << m;
    EXPECT_NE(m.find("--model"), std::string::npos) << m;
  }
}

TEST(ResolveModelPath, GivenTheDefault_WhenResolved_ThenTheShippedRecurrentPaperModelUnder32MiB) {
  const auto p = resolve_model_path(DetectorConfig{}.model);
  EXPECT_LT(std::filesystem::file_size(p), 32u << 20) << p;
  const auto model = load_detector_model(p, 1);
  EXPECT_EQ(model->architecture(), "recurrent_detector");
  EXPECT_TRUE(model->recurrent());
  EXPECT_EQ(model->parameter_count(), 14'880'353);
  // An fp16 file: both head layers run from half weight copies where the CPU has F16C.
  EXPECT_EQ(model->half_weight_layers(), nn::half_weights_supported() ? 2 : 0);
  EXPECT_EQ(model->model().parameter_count(), 14'880'353);
  EXPECT_EQ(model->half_weight_layers(), 0);  // the parameters were handed out: copies dropped
}

TEST(ResolveModelPath, GivenRelativePathInSourceTree_WhenResolved_ThenFoundThere) {
  const auto p = resolve_model_path("params/detector.yaml");  // any file of the tree
  EXPECT_TRUE(std::filesystem::is_regular_file(p));
  EXPECT_THROW(resolve_model_path("no/such/model.evnn"), std::runtime_error);
}

}  // namespace
}  // namespace evrace::detector
