// `evrace model info | stamp`: the contract printed, the metadata written over the same weights,
// and a version-1 file refused until its label policy is said.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "detector_test_util.hpp"
#include "evrace/detector/detector_model.hpp"
#include "evrace/nn/model_file.hpp"
#include "test_cli_support.hpp"

namespace evrace::tools::test {
namespace {

namespace fs = std::filesystem;

TEST(CliModel, GivenTheShippedModel_WhenInfoIsAsked_ThenItsContractIsPrinted) {
  const auto r = run_evrace({"model", "info", std::string(EVRACE_SOURCE_DIR) + "/models/gate_detector.evnn"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "recurrent_detector")) << r.out;
  EXPECT_TRUE(contains(r.out, "window_events              10000")) << r.out;
  EXPECT_TRUE(contains(r.out, "sensor                     240x180")) << r.out;
  EXPECT_TRUE(contains(r.out, "label_policy               inside")) << r.out;
}

TEST(CliModel, GivenAModel_WhenStamped_ThenTheSameWeightsCarryTheMetadata) {
  const fs::path dir = scratch_dir();
  auto model = detector::random_detector_model(3, 1, detector::test::tiny_config());
  nn::save_model(dir / "in.evnn", model->model(), nn::StorageType::kFloat16);
  const auto r = run_evrace({"model", "stamp", (dir / "in.evnn").string(), "-o", (dir / "out.evnn").string(), "--set",
                             "window_events=5000", "--set", "label_policy=nearest", "--set", "recipe=unit test"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nn::ModelFileHeader h = nn::read_model_header(dir / "out.evnn");
  EXPECT_EQ(h.metadata.at("window_events"), "5000");
  EXPECT_EQ(h.metadata.at("label_policy"), "nearest");
  EXPECT_EQ(h.metadata.at("recipe"), "unit test");
  auto a = detector::load_detector_model(dir / "in.evnn", 1);
  auto b = detector::load_detector_model(dir / "out.evnn", 1);
  const auto pa = a->model().parameters();
  const auto pb = b->model().parameters();
  ASSERT_EQ(pa.size(), pb.size());
  for (size_t i = 0; i < pa.size(); ++i) EXPECT_TRUE(*pa[i].value == *pb[i].value) << pa[i].name;
  EXPECT_EQ(h.tensors.front().dtype, nn::StorageType::kFloat16);  // still half storage
}

TEST(CliModel, GivenBadValuesOrTheSameOutput_WhenStamped_ThenAnErrorNamesThemAndNothingIsWritten) {
  const fs::path dir = scratch_dir();
  auto model = detector::random_detector_model(3, 1, detector::test::tiny_config());
  nn::save_model(dir / "in.evnn", model->model());
  auto r = run_evrace({"model", "stamp", (dir / "in.evnn").string(), "-o", (dir / "out.evnn").string(), "--set",
                       "nms_iou=2", "--set", "label_policy=nearest"});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(contains(r.err, "nms_iou")) << r.err;
  EXPECT_TRUE(contains(r.err, "'2'")) << r.err;
  EXPECT_FALSE(fs::exists(dir / "out.evnn"));
  r = run_evrace({"model", "stamp", (dir / "in.evnn").string(), "-o", (dir / "in.evnn").string(), "--set",
                  "label_policy=nearest"});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(contains(r.err, "input file")) << r.err;
  r = run_evrace({"model", "stamp", (dir / "in.evnn").string(), "-o", (dir / "out.evnn").string(), "--set", "colour"});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(contains(r.err, "KEY=VALUE")) << r.err;
}

}  // namespace
}  // namespace evrace::tools::test
