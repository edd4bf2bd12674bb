// Offline detection over a recording: library run (npy read back by events' reader, JSON parsed,
// reproducible), and `evrace detect` end to end with its error paths.
#include <gtest/gtest.h>

#include <fmt/core.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "detector_test_util.hpp"
#include "evrace/detector/offline_detect.hpp"
#include "evrace/events/boxes.hpp"
#include "evrace/events/files.hpp"
#include "evrace/nn/model_file.hpp"
#ifdef EVRACE_HAVE_BIN
#include "test_cli_support.hpp"
#endif

namespace evrace::detector {
namespace {

using test::random_events;
using test::temp_dir;

std::filesystem::path write_dat(const std::filesystem::path& dir, size_t n, events::Resolution sensor = {60, 50}) {
  const auto path = dir / "rec_td.dat";
  auto w = events::open_writer(path, sensor);
  w->write(random_events(n, sensor.width, sensor.height, 11, 1000));
  w->close();
  return path;
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream f(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>());
}

TEST(OfflineDetect, GivenSmallDat_WhenRun_ThenOneResultPerFullWindowAndOutputsReadBack) {
  const auto dir = temp_dir("offline_lib");
  const auto rec = write_dat(dir, 3500);
  auto model = test::tiny_model(3);
  test::force_output(*model, nn::Box{16, 11, 20, 30}, 0.9);
  DetectorConfig config = test::test_config(1000);
  OfflineOptions o;
  o.recording = rec;
  o.read_chunk_events = 700;
  uint64_t progress_calls = 0;
  o.progress = [&](uint64_t, uint64_t) { ++progress_calls; };
  const OfflineRun run = run_offline(*model, config, 0.5, o);
  EXPECT_GT(progress_calls, 0u);
  ASSERT_EQ(run.windows.size(), 3u);
  EXPECT_EQ(run.summary.trailing_events, 500u);
  EXPECT_EQ(run.summary.events, 3500u);
  EXPECT_EQ(run.summary.detections, 3u);
  write_offline_outputs(run, dir / "out_bbox.npy", dir / "out.json");

  const auto boxes = events::read_boxes(dir / "out_bbox.npy");
  ASSERT_EQ(boxes.size(), 3u);
  EXPECT_EQ(boxes[0].t_us, 1000u + 999u);  // the window's last event
  EXPECT_EQ(boxes[2].t_us, 1000u + 2999u);
  EXPECT_NEAR(boxes[1].x, 10.0, 1e-3);
  EXPECT_NEAR(boxes[1].y, 10.0, 1e-3);
  EXPECT_NEAR(boxes[1].w, 30.0, 1e-3);
  EXPECT_NEAR(boxes[1].h, 20.0, 1e-3);
  EXPECT_NEAR(boxes[1].confidence, 0.9, 1e-5);
  EXPECT_EQ(boxes[1].class_id, 0u);
  EXPECT_EQ(boxes[1].track_id, 0u);

  const auto doc = nlohmann::json::parse(slurp(dir / "out.json"));
  EXPECT_EQ(doc["summary"]["windows"], 3);
  EXPECT_EQ(doc["summary"]["sensor_width"], 60);
  ASSERT_EQ(doc["windows"].size(), 3u);
  EXPECT_EQ(doc["windows"][0]["events"], 1000);
  EXPECT_EQ(doc["windows"][0]["t_us"], 1999);
  EXPECT_GT(doc["windows"][0]["active_sites"].get<int>(), 0);
  EXPECT_EQ(doc["windows"][0]["detections"].size(), 1u);
}

TEST(OfflineDetect, GivenSameInput_WhenRunTwice_ThenNpyAndJsonBitIdentical) {
  const auto dir = temp_dir("offline_repro");
  const auto rec = write_dat(dir, 3000);
  for (int k = 0; k < 2; ++k) {
    auto model = test::tiny_model(4, k + 1);  // 1 then 2 threads
    test::bias_output(*model, nn::Box{16, 11, 20, 30}, 0.7);
    OfflineOptions o;
    o.recording = rec;
    const OfflineRun run = run_offline(*model, test::test_config(1000), 0.0, o);
    // (fmt, not "r" + std::to_string(k): GCC 12 -O3 warns falsely on that, -Wrestrict)
    write_offline_outputs(run, dir / fmt::format("r{}_bbox.npy", k), dir / fmt::format("r{}.json", k));
  }
  EXPECT_EQ(slurp(dir / "r0_bbox.npy"), slurp(dir / "r1_bbox.npy"));
  // The JSON names the thread count; everything else must agree.
  auto a = nlohmann::json::parse(slurp(dir / "r0.json"));
  auto b = nlohmann::json::parse(slurp(dir / "r1.json"));
  a["summary"].erase("threads");
  b["summary"].erase("threads");
  EXPECT_EQ(a, b);
  EXPECT_FALSE(events::read_boxes(dir / "r0_bbox.npy").empty());
}

TEST(OfflineDetect, GivenSensorTooLargeForPlane_WhenRun_ThenErrorNamesRecordingAndSizes) {
  const auto dir = temp_dir("offline_unfit");
  const auto path = dir / "big_td.dat";
  auto w = events::open_writer(path, {240, 180});
  w->write(random_events(100, 240, 180, 1));
  w->close();
  auto model = test::tiny_model();
  OfflineOptions o;
  o.recording = path;
  try {
    run_offline(*model, test::test_config(), 0.3, o);
    FAIL() << "expected an error";
  } catch (const std::invalid_argument& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("big_td.dat"), std::string::npos) << m;
    EXPECT_NE(m.find("240x180"), std::string::npos) << m;
  }
}

#ifdef EVRACE_HAVE_BIN
using tools::test::contains;
using tools::test::run_evrace;

TEST(EvraceDetect, GivenDatAndTinyModelFile_WhenRun_ThenWritesNpyAndJsonAndPrintsSummary) {
  const auto dir = temp_dir("cli_ok");
  const auto rec = write_dat(dir, 2500);
  auto model = test::tiny_model(2);
  test::force_output(*model, nn::Box{16, 11, 20, 30}, 0.9);
  nn::save_model(dir / "tiny.evnn", model->model());
  const auto out = dir / "det";
  const auto r = run_evrace({"detect", rec.string(), "--model", (dir / "tiny.evnn").string(), "-o",
                             out.string(), "-p", "window_events:=1000", "--no-progress"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(contains(r.out, "2 windows")) << r.out;
  const auto boxes = events::read_boxes(dir / "det_bbox.npy");
  ASSERT_EQ(boxes.size(), 2u);  // offline threshold 0.3 < 0.9
  EXPECT_NEAR(boxes[0].x, 10.0, 1e-3);
  const auto doc = nlohmann::json::parse(slurp(dir / "det.json"));
  EXPECT_EQ(doc["summary"]["windows"], 2);
  EXPECT_EQ(doc["summary"]["confidence_threshold"], 0.3);
}

TEST(EvraceDetect, GivenThresholdAboveScore_WhenRun_ThenNoBoxes) {
  const auto dir = temp_dir("cli_threshold");
  const auto rec = write_dat(dir, 1000);
  auto model = test::tiny_model(2);
  test::force_output(*model, nn::Box{16, 11, 20, 30}, 0.9);
  nn::save_model(dir / "tiny.evnn", model->model());
  const auto r = run_evrace({"detect", rec.string(), "--model", (dir / "tiny.evnn").string(), "-o",
                             (dir / "det").string(), "-p", "window_events:=1000", "--threshold", "0.95"});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(events::read_boxes(dir / "det_bbox.npy").empty());
}

TEST(EvraceDetect, GivenCorruptModelFile_WhenRun_ThenNonZeroExitNamingTheFile) {
  const auto dir = temp_dir("cli_corrupt");
  const auto rec = write_dat(dir, 1000);
  std::ofstream(dir / "bad.evnn") << "EVRNNMOD but then nothing sensible";
  const auto r = run_evrace({"detect", rec.string(), "--model", (dir / "bad.evnn").string(), "-o",
                             (dir / "det").string()});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(contains(r.err, "bad.evnn")) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "det_bbox.npy"));
}

// The shipped model records its DAVIS240 sensor: another sensor's recording is refused.
TEST(EvraceDetect, GivenARecordingOfAnotherSensor_WhenRunWithTheShippedModel_ThenTheErrorNamesBothSensors) {
  const auto dir = temp_dir("cli_other_sensor");
  const auto rec = write_dat(dir, 25'000);
  const auto r = run_evrace({"detect", rec.string(), "-o", (dir / "det").string()});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(contains(r.err, "240x180")) << r.err;
  EXPECT_TRUE(contains(r.err, "60x50")) << r.err;
  EXPECT_TRUE(contains(r.err, "rec_td.dat")) << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "det_bbox.npy"));
}

TEST(EvraceDetect, GivenNoModelOption_WhenRun_ThenTheShippedModelIsUsed) {
  const auto dir = temp_dir("cli_default");
  const auto rec = write_dat(dir, 25'000, {240, 180});
  const auto r = run_evrace({"detect", rec.string(), "-o", (dir / "det").string()});
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::ifstream json(dir / "det.json");
  const std::string text((std::istreambuf_iterator<char>(json)), std::istreambuf_iterator<char>());
  EXPECT_TRUE(contains(text, "gate_detector.evnn")) << text;
  EXPECT_TRUE(contains(text, "recurrent_detector")) << text;
}

TEST(EvraceDetect, GivenBadParam_WhenRun_ThenNonZeroExitNamingTheKey) {
  const auto dir = temp_dir("cli_param");
  const auto rec = write_dat(dir, 1000);
  const auto r = run_evrace({"detect", rec.string(), "-p", "nms_iou:=7", "-o", (dir / "det").string()});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(contains(r.err, "nms_iou")) << r.err;
}

TEST(EvraceDetect, GivenMissingRecording_WhenRun_ThenNonZeroExitNamingIt) {
  const auto dir = temp_dir("cli_missing");
  auto model = test::tiny_model(2);
  nn::save_model(dir / "tiny.evnn", model->model());
  const auto r = run_evrace({"detect", (dir / "nope_td.dat").string(), "--model",
                             (dir / "tiny.evnn").string(), "-o", (dir / "det").string()});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_TRUE(contains(r.err, "nope_td.dat")) << r.err;
}
#endif

}  // namespace
}  // namespace evrace::detector
