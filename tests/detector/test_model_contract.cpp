// The model file as the contract (model_contract.hpp): metadata written and read back, old
// version-1 files readable with the old defaults, and a window size, mapping or sensor other
// than the model's refused with both values named; thresholds from the model unless set.
#include <gtest/gtest.h>

#include <cstring>
#include <fstream>
#include <iterator>

#include "detector_test_util.hpp"
#include "evrace/detector/detection_pipeline.hpp"
#include "evrace/detector/model_contract.hpp"
#include "evrace/nn/binary_io.hpp"
#include "evrace/nn/model_file.hpp"

namespace evrace::detector {
namespace {

using test::temp_dir;

ModelContract sample_contract() {
  ModelContract c;
  c.window_events = 5'000;
  c.plane_mapping = events::PlaneMapping::Mode::Pad;
  c.sensor = {60, 50};
  c.confidence_threshold = 0.25;
  c.live_confidence_threshold = 0.55;
  c.nms_iou = 0.3;
  c.label_policy = events::LabelPolicy::Nearest;
  c.recipe = "test recipe";
  c.training_data = "real (datagen real-like, seed 202)";
  return c;
}

std::filesystem::path saved_with(const std::string& name, const nn::ModelMetadata& metadata) {
  const auto path = temp_dir("contract") / name;
  auto model = test::tiny_model(5);
  nn::save_model(path, model->model(), nn::StorageType::kFloat32, metadata);
  return path;
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(ModelContract, GivenMetadata_WhenSavedAndLoaded_ThenTheDetectorHasTheSameContract) {
  const auto path = saved_with("m.evnn", to_metadata(sample_contract()));
  auto model = load_detector_model(path, 1);
  const ModelContract& c = model->contract();
  EXPECT_TRUE(c.from_file);
  EXPECT_EQ(c.window_events, 5'000u);
  EXPECT_EQ(c.sensor.width, 60u);
  EXPECT_EQ(c.sensor.height, 50u);
  EXPECT_DOUBLE_EQ(c.confidence_threshold, 0.25);
  EXPECT_DOUBLE_EQ(c.live_confidence_threshold, 0.55);
  EXPECT_DOUBLE_EQ(c.nms_iou, 0.3);
  EXPECT_EQ(c.label_policy, events::LabelPolicy::Nearest);
  EXPECT_EQ(c.recipe, "test recipe");
  EXPECT_EQ(c.training_data, "real (datagen real-like, seed 202)");
}

// A version-1 file: the same bytes without the metadata count, version 1, checksum redone.
TEST(ModelContract, GivenAVersionOneFile_WhenLoaded_ThenItRunsWithTheOldDefaults) {
  const auto v2 = saved_with("v2.evnn", {});
  std::ifstream in(v2, std::ios::binary);
  std::vector<uint8_t> bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  const nn::ModelFileHeader h = nn::read_model_header(v2);
  size_t at = 8 + 4 + 4 + h.architecture.size() + 4;
  for (const char* name : {"rows", "cols", "input_channels", "channels1", "channels2", "channels3", "channels4",
                                  "channels5", "reduce_channels", "hidden_features", "boxes_per_cell", "classes"}) {
    at += 4 + std::strlen(name) + 8;
  }
  bytes.erase(bytes.begin() + static_cast<std::ptrdiff_t>(at), bytes.begin() + static_cast<std::ptrdiff_t>(at + 4));
  const uint32_t one = 1;
  std::memcpy(bytes.data() + 8, &one, 4);
  const uint64_t sum = nn::binio::fnv1a64(bytes.data(), bytes.size() - 8);
  std::memcpy(bytes.data() + bytes.size() - 8, &sum, 8);
  const auto v1 = temp_dir("contract") / "v1.evnn";
  std::ofstream(v1, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()),
                                             static_cast<std::streamsize>(bytes.size()));
  auto model = load_detector_model(v1, 1);
  EXPECT_EQ(nn::read_model_header(v1).format_version, 1u);
  EXPECT_FALSE(model->contract().from_file);
  EXPECT_EQ(model->contract().label_policy, events::LabelPolicy::Inside);
  EXPECT_EQ(model->contract().window_events, 10'000u);
  DetectorConfig config = test::test_config();
  config.window_events = 123;
  config.explicit_keys.insert("window_events");
  EXPECT_EQ(resolve_config(config, *model).window_events, 123u);  // nothing recorded, nothing checked
}

TEST(ModelContract, GivenAnotherWindowSize_WhenThePipelineIsBuilt_ThenTheErrorNamesBothValues) {
  auto model = load_detector_model(saved_with("w.evnn", to_metadata(sample_contract())), 1);
  DetectorConfig config = test::test_config();
  config.window_events = 10'000;
  const std::string err = error_of([&] { DetectionPipeline p(*model, config, 0.3); });
  EXPECT_NE(err.find("5000 events"), std::string::npos) << err;
  EXPECT_NE(err.find("10000"), std::string::npos) << err;
  EXPECT_NE(err.find("w.evnn"), std::string::npos) << err;
}

TEST(ModelContract, GivenParams_WhenResolved_ThenModelValuesUnlessSetAndAnExplicitMismatchIsAnError) {
  auto model = load_detector_model(saved_with("r.evnn", to_metadata(sample_contract())), 1);
  DetectorConfig config;  // no keys set: everything from the model
  const DetectorConfig r = resolve_config(config, *model);
  EXPECT_EQ(r.window_events, 5'000u);
  EXPECT_DOUBLE_EQ(r.confidence_threshold, 0.55);
  EXPECT_DOUBLE_EQ(r.offline_confidence_threshold, 0.25);
  EXPECT_DOUBLE_EQ(r.nms_iou, 0.3);
  config.nms_iou = 0.2;
  config.explicit_keys.insert("nms_iou");
  EXPECT_DOUBLE_EQ(resolve_config(config, *model).nms_iou, 0.2);  // an explicit threshold wins
  config.window_events = 5'000;
  config.explicit_keys.insert("window_events");
  EXPECT_EQ(resolve_config(config, *model).window_events, 5'000u);  // explicit and equal: fine
  config.window_events = 10'000;
  std::string err = error_of([&] { resolve_config(config, *model); });
  EXPECT_NE(err.find("5000"), std::string::npos) << err;
  EXPECT_NE(err.find("10000"), std::string::npos) << err;
  config.window_events = 5'000;
  config.plane_mode = "resize";
  config.explicit_keys.insert("plane_mode");
  err = error_of([&] { resolve_config(config, *model); });
  EXPECT_NE(err.find("'pad'"), std::string::npos) << err;
  EXPECT_NE(err.find("'resize'"), std::string::npos) << err;
}

TEST(ModelContract, GivenEventsOfAnotherSensor_WhenRun_ThenTheErrorNamesBothSensors) {
  auto model = load_detector_model(saved_with("s.evnn", to_metadata(sample_contract())), 1);
  WindowInference inference(*model, events::PlaneMapping::Mode::Pad, {});
  WindowJob job;
  job.sensor = {40, 30};
  job.events = test::random_events(100, 40, 30, 1);
  const std::string err = error_of([&] { inference.run(job); });
  EXPECT_NE(err.find("60x50"), std::string::npos) << err;
  EXPECT_NE(err.find("40x30"), std::string::npos) << err;
  job.sensor = {60, 50};
  job.events = test::random_events(100, 60, 50, 1);
  EXPECT_TRUE(inference.run(job).ran);
}

TEST(ModelContract, GivenBadMetadata_WhenLoaded_ThenTheErrorNamesTheFileKeyAndValue) {
  nn::ModelMetadata m = to_metadata(sample_contract());
  m["window_events"] = "lots";
  std::string err = error_of([&] { load_detector_model(saved_with("bad.evnn", m), 1); });
  EXPECT_NE(err.find("bad.evnn"), std::string::npos) << err;
  EXPECT_NE(err.find("window_events"), std::string::npos) << err;
  EXPECT_NE(err.find("lots"), std::string::npos) << err;
  m = to_metadata(sample_contract());
  m["colour"] = "red";
  err = error_of([&] { load_detector_model(saved_with("unknown.evnn", m), 1); });
  EXPECT_NE(err.find("unknown metadata key 'colour'"), std::string::npos) << err;
  m = to_metadata(sample_contract());
  m["label_policy"] = "middle";
  err = error_of([&] { load_detector_model(saved_with("labels.evnn", m), 1); });
  EXPECT_NE(err.find("middle"), std::string::npos) << err;
}

}  // namespace
}  // namespace evrace::detector
