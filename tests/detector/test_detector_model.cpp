// Model files in the detector: a saved tiny model loads with its own ModelConfig and gives the
// same outputs; missing, corrupt, truncated and wrong-architecture files give errors naming the
// file.
#include <gtest/gtest.h>

#include <fstream>

#include "detector_test_util.hpp"
#include "evrace/detector/detection_pipeline.hpp"
#include "evrace/nn/model_file.hpp"

namespace evrace::detector {
namespace {

using test::random_events;
using test::temp_dir;
using test::tiny_config;

std::string load_error(const std::filesystem::path& p) {
  try {
    load_detector_model(p, 1);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(DetectorModelFile, GivenSavedTinyModel_WhenLoaded_ThenSameDetections) {
  const auto dir = temp_dir("model_roundtrip");
  auto original = test::tiny_model(5);
  test::bias_output(*original, nn::Box{16, 11, 20, 30}, 0.7);
  nn::save_model(dir / "tiny.evnn", original->model());
  auto loaded = load_detector_model(dir / "tiny.evnn", 1);
  EXPECT_EQ(loaded->architecture(), "recurrent_detector");
  EXPECT_EQ(loaded->config().rows, 63);
  EXPECT_EQ(loaded->geometry().grid_rows, 1);
  const auto ev = random_events(2000, 60, 50, 1);
  DetectionPipeline a(*original, test::test_config(), 0.0);
  DetectionPipeline b(*loaded, test::test_config(), 0.0);
  const auto ra = a.push(ev, {60, 50});
  const auto rb = b.push(ev, {60, 50});
  ASSERT_EQ(ra.size(), 2u);
  ASSERT_EQ(rb.size(), 2u);
  for (size_t w = 0; w < 2; ++w) {
    EXPECT_EQ(ra[w].outputs, rb[w].outputs);
    ASSERT_FALSE(ra[w].detections.empty());
    ASSERT_EQ(ra[w].detections.size(), rb[w].detections.size());
    for (size_t i = 0; i < ra[w].detections.size(); ++i) {
      EXPECT_EQ(ra[w].detections[i].score, rb[w].detections[i].score);
    }
  }
}

TEST(DetectorModelFile, GivenMissingFile_WhenLoaded_ThenErrorNamesIt) {
  const std::string e = load_error("/nonexistent/dir/m.evnn");
  EXPECT_NE(e.find("/nonexistent/dir/m.evnn"), std::string::npos) << e;
}

TEST(DetectorModelFile, GivenTruncatedFile_WhenLoaded_ThenErrorNamesFile) {
  const auto dir = temp_dir("model_truncated");
  auto m = test::tiny_model(6);
  nn::save_model(dir / "t.evnn", m->model());
  std::filesystem::resize_file(dir / "t.evnn", std::filesystem::file_size(dir / "t.evnn") - 10);
  const std::string e = load_error(dir / "t.evnn");
  EXPECT_NE(e.find("t.evnn"), std::string::npos) << e;
}

TEST(DetectorModelFile, GivenNotAModelFile_WhenLoaded_ThenBadMagicNamed) {
  const auto dir = temp_dir("model_garbage");
  std::ofstream(dir / "g.evnn") << "this is not a model file at all, just text";
  const std::string e = load_error(dir / "g.evnn");
  EXPECT_NE(e.find("g.evnn"), std::string::npos) << e;
}

TEST(DetectorModelFile, GivenDenseVggFile_WhenLoaded_ThenArchitectureRejectedWithFileName) {
  const auto dir = temp_dir("model_dense");
  nn::ModelConfig c = tiny_config();
  nn::DenseVgg dense(c);
  dense.initialize(1);
  nn::save_model(dir / "dense.evnn", dense);
  const std::string e = load_error(dir / "dense.evnn");
  EXPECT_NE(e.find("dense.evnn"), std::string::npos) << e;
  EXPECT_NE(e.find("dense_vgg"), std::string::npos) << e;
}

TEST(DetectorModelFile, GivenThreeInputChannels_WhenBuilt_ThenRejected) {
  nn::ModelConfig c = tiny_config();
  c.input_channels = 3;
  EXPECT_THROW(random_detector_model(1, 1, c), std::invalid_argument);
}

}  // namespace
}  // namespace evrace::detector

namespace evrace::detector {
namespace {

// bench detector runs a network it owns through a borrowing DetectorModel: counting the
// parameters there must not drop the half weight copies (it did: fc1 took twice as long).
TEST(DetectorModelFile, GivenAnFp16ModelBorrowed_WhenWrapped_ThenItsHalfWeightCopiesStay) {
  const auto dir = test::temp_dir("model_borrowed");
  auto original = test::tiny_model(5);
  nn::save_model(dir / "half.evnn", original->model(), nn::StorageType::kFloat16);
  auto owner = load_detector_model(dir / "half.evnn", 1);
  const int halves = owner->half_weight_layers();
  DetectorModel view(owner->model(), 1, "view");
  EXPECT_EQ(view.half_weight_layers(), halves);
  EXPECT_EQ(owner->half_weight_layers(), halves);
}

}  // namespace
}  // namespace evrace::detector
