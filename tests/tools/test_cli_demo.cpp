// `evrace demo`: the detector demo over DDS with a small model written here, its errors, and the
// transport demo (--events-only).
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <regex>
#include <string>

#include <gtest/gtest.h>

#include "evrace/detector/detector_model.hpp"
#include "evrace/nn/model_file.hpp"
#include "detector_test_util.hpp"
#include "test_cli_support.hpp"

namespace evrace::tools::test {
namespace {

namespace fs = std::filesystem;

// A tiny network on the paper's plane whose head ignores its input: every window decodes to the
// same plane-filling box (score sigmoid(3) = 0.95), so each processed window has one detection.
fs::path write_constant_box_model(const fs::path& dir, int32_t rows = 191, int32_t cols = 255) {
  auto model = detector::random_detector_model(5, 1, detector::test::tiny_config(rows, cols));
  for (const nn::Parameter& p : model->model().parameters()) {
    if (p.name == "head.fc2.weight") p.value->setZero();
    if (p.name == "head.fc2.bias") p.value->setConstant(3.0f);
  }
  const fs::path path = dir / "constant.evnn";
  nn::save_model(path, model->model());
  return path;
}

// The demo's participants use the ROS topic names; a DDS domain of this test process's own keeps
// them apart from other DDS tests running in parallel (the child evrace inherits it).
void own_dds_domain() {
  const std::string domain = std::to_string(1 + (::getpid() + 53) % 230);
  ::setenv("ROS_DOMAIN_ID", domain.c_str(), 1);
}

uint64_t number_after(const std::string& text, const std::string& pattern) {
  std::smatch m;
  if (!std::regex_search(text, m, std::regex(pattern))) return 0;
  return std::stoull(m[1].str());
}

// The README's main job: no model option, so the shipped models/gate_detector.evnn runs.
TEST(CliDemo, GivenNoModelOption_WhenDemoRuns_ThenTheShippedRecurrentModelProcessesWindows) {
  own_dds_domain();
  const fs::path dir = scratch_dir();
  const auto r = run_evrace({"demo", "--duration-s", "2", "--out-dir", (dir / "pictures").string()});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_TRUE(contains(r.out, "gate_detector.evnn")) << r.out;
  EXPECT_TRUE(contains(r.out, "recurrent_detector")) << r.out;
  EXPECT_TRUE(contains(r.out, "14880353") || contains(r.out, "14,880,353")) << r.out;
  EXPECT_GT(number_after(r.out, R"(windows +\d+ completed \([0-9.]+/s\), (\d+) processed)"), 0u) << r.out;
  EXPECT_TRUE(fs::is_regular_file(dir / "pictures" / "detections.png")) << r.out;
}

TEST(CliDemo, GivenModel_WhenDemoRunsTwoSeconds_ThenWindowsProcessedScoredAndPicturesWritten) {
  own_dds_domain();
  const fs::path dir = scratch_dir();
  const fs::path model = write_constant_box_model(dir);
  const fs::path out = dir / "pictures";
  // Small windows: enough of them in 2 s even when the simulator gets little CPU.
  const auto r = run_evrace({"demo", "--duration-s", "2", "--model", model.string(), "--out-dir",
                             out.string(), "--threshold", "0.5", "-p", "window_events:=2000"});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_TRUE(contains(r.out, "participant 'driver': simulator (real-like data set seed 1, recording 0")) << r.out;
  EXPECT_TRUE(contains(r.out, "recurrent_detector")) << r.out;
  EXPECT_TRUE(contains(r.out, "2000 events per window")) << r.out;
  EXPECT_TRUE(contains(r.out, "[demo    1 s]")) << r.out;
  const uint64_t processed = number_after(r.out, R"(windows +\d+ completed \([0-9.]+/s\), (\d+) processed)");
  EXPECT_GT(processed, 0u) << r.out;
  // The constant head gives a box in every window the viewer received.
  const uint64_t received = number_after(r.out, R"(boxes +\d+ in (\d+) windows received)");
  EXPECT_GT(received, 0u) << r.out;
  EXPECT_TRUE(contains(r.out, std::to_string(received) + " of them (100.0 %)")) << r.out;
  EXPECT_GT(number_after(r.out, R"(truth +(\d+) windows scored)"), 0u) << r.out;
  for (const char* name : {"detections.png", "detections.avi"}) {
    ASSERT_TRUE(fs::is_regular_file(out / name)) << name << "\n" << r.out;
    EXPECT_GT(fs::file_size(out / name), 1000u) << name;
    EXPECT_TRUE(contains(r.out, (out / name).string())) << r.out;
  }
  EXPECT_TRUE(contains(r.out, "o = largest detection")) << r.out;
}

TEST(CliDemo, GivenMissingModel_WhenDemo_ThenExitNonZeroAndErrorNamesPathAndWhatToDo) {
  const fs::path missing = scratch_dir() / "no_such_model.evnn";
  const auto r = run_evrace({"demo", "--duration-s", "1", "--model", missing.string(), "--no-picture"});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(contains(r.err, missing.string())) << r.err;
  EXPECT_TRUE(contains(r.err, "evrace train")) << r.err;
  EXPECT_FALSE(contains(r.out, "Summary")) << r.out;
}

TEST(CliDemo, GivenCorruptModel_WhenDemo_ThenExitNonZeroAndErrorNamesTheFile) {
  const fs::path dir = scratch_dir();
  const fs::path model = write_constant_box_model(dir);
  fs::resize_file(model, fs::file_size(model) / 2);
  const auto r = run_evrace({"demo", "--duration-s", "1", "--model", model.string(), "--no-picture"});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(contains(r.err, model.string())) << r.err;
}

TEST(CliDemo, GivenModelForASmallerPlane_WhenDemo_ThenExitNonZeroAndErrorNamesModelAndSensor) {
  const fs::path dir = scratch_dir();
  const fs::path model = write_constant_box_model(dir, 96, 128);
  const auto r = run_evrace({"demo", "--duration-s", "1", "--model", model.string(), "--no-picture"});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(contains(r.err, model.string())) << r.err;
  EXPECT_TRUE(contains(r.err, "240x180")) << r.err;
}

TEST(CliDemo, GivenEventsOnly_WhenDemoOneSecond_ThenTheTransportSummaryIsPrinted) {
  own_dds_domain();
  const auto r = run_evrace({"demo", "--events-only", "--duration-s", "1"});
  ASSERT_EQ(r.exit_code, 0) << r.out << r.err;
  EXPECT_TRUE(contains(r.out, "evrace demo --events-only")) << r.out;
  EXPECT_TRUE(contains(r.out, "Summary over")) << r.out;
  EXPECT_TRUE(contains(r.out, "  published  ")) << r.out;
  EXPECT_TRUE(contains(r.out, "  received   ")) << r.out;
  EXPECT_GT(number_after(r.out, R"(received +(\d+) packets)"), 0u) << r.out;
}

TEST(CliDemo, GivenTransportOptionWithoutEventsOnly_WhenDemo_ThenCliError) {
  const auto r = run_evrace({"demo", "--rate-eps", "1e5"});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(contains(r.err, "--events-only")) << r.err;
}

}  // namespace
}  // namespace evrace::tools::test
