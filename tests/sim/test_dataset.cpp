#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>
#include <unistd.h>  // getpid

#include "evrace/events/boxes.hpp"
#include "evrace/events/files.hpp"
#include "evrace/sim/dataset.hpp"

namespace evrace::sim {
namespace {

namespace fs = std::filesystem;

DatasetOptions tiny(Preset preset, uint32_t n) {
  DatasetOptions o;
  o.preset = preset;
  o.recordings = n;
  o.duration_s = 0.2;
  o.seed = 11;
  o.tool_version = "test";
  return o;
}

fs::path fresh_dir(const std::string& name) {
  // Per process: ctest may run these tests in parallel processes.
  const fs::path dir = fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir;
}

std::string bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Dataset, GivenSimPresetWhenPlannedThenNamesCarryThresholdAndParseBack) {
  const auto plans = plan_dataset(tiny(Preset::Sim, 10));
  ASSERT_EQ(plans.size(), 10u);
  int train = 0, val = 0, test = 0;
  for (const RecordingPlan& p : plans) {
    train += p.split == "train";
    val += p.split == "val";
    test += p.split == "test";
    const auto name = parse_recording_name(p.stem + "_td.dat");
    ASSERT_TRUE(name.has_value()) << p.stem;
    ASSERT_TRUE(name->threshold.has_value());
    EXPECT_DOUBLE_EQ(*name->threshold, p.threshold);
    EXPECT_EQ(name->unix_time, p.unix_time);
    EXPECT_GE(p.threshold, 0.2);
    EXPECT_LE(p.threshold, 0.5);
    EXPECT_EQ(p.config.events.threshold_on, p.threshold);
    EXPECT_EQ(p.config.events.threshold_off, p.threshold);
  }
  EXPECT_EQ(train, 8);
  EXPECT_EQ(val, 1);
  EXPECT_EQ(test, 1);
  EXPECT_NE(plans[0].config.seed, plans[1].config.seed);
  EXPECT_NE(plans[0].stem, plans[1].stem);
}

TEST(Dataset, GivenRealLikePresetWhenPlannedThenLightAndGatePlacementAreInTheName) {
  const auto plans = plan_dataset(tiny(Preset::RealLike, 6));
  std::vector<std::string> lights;
  int moved = 0;
  for (const RecordingPlan& p : plans) {
    const auto name = parse_recording_name(p.stem + "_bbox.npy");
    ASSERT_TRUE(name.has_value()) << p.stem;
    EXPECT_FALSE(name->threshold.has_value());
    EXPECT_EQ(name->light, p.light);
    EXPECT_EQ(name->gates_moved, p.gates_moved);
    EXPECT_EQ(p.config.scene.gates_moved, p.gates_moved);
    EXPECT_EQ(p.config.camera.hfov_deg, 60.0);
    EXPECT_GT(p.config.events.shot_noise_rate_hz, SimConfig{}.events.shot_noise_rate_hz);
    lights.push_back(p.light);
    moved += p.gates_moved;
  }
  EXPECT_EQ(lights, (std::vector<std::string>{"100", "50", "varied", "100", "50", "varied"}));
  EXPECT_EQ(moved, 3);
  EXPECT_EQ(plans[1].config.scene.lights.level, 0.5);
  EXPECT_GT(plans[2].config.scene.lights.flicker_depth, 0.0);
  EXPECT_NE(plans[3].stem.find("_100light_gatemoved"), std::string::npos) << plans[3].stem;
}

TEST(Dataset, GivenNamesWhenParsedThenBadOnesAreRejected) {
  const auto ok = parse_recording_name("17-04-2025_10-26-10_1744885570_0.30_td.dat");
  ASSERT_TRUE(ok.has_value());
  EXPECT_EQ(ok->day, 17);
  EXPECT_EQ(ok->month, 4);
  EXPECT_EQ(ok->year, 2025);
  EXPECT_EQ(ok->hour, 10);
  EXPECT_DOUBLE_EQ(*ok->threshold, 0.30);
  EXPECT_EQ(format_date(1744885570), "17-04-2025_10-26-10");
  EXPECT_FALSE(parse_recording_name("17-04-2025_10-26-11_1744885570_0.30").has_value());  // date != unix
  EXPECT_FALSE(parse_recording_name("17-04-2025_10-26-10_1744885570_0.3x").has_value());
  EXPECT_FALSE(parse_recording_name("17-04-2025_10-26-10_1744885570_70light").has_value());
  EXPECT_FALSE(parse_recording_name("17-04-2025_10-26-10_1744885570_50light_gateup").has_value());
  EXPECT_FALSE(parse_recording_name("recording_td.dat").has_value());
}

TEST(Dataset, GivenBadOptionsWhenPlannedThenErrorNamesTheOption) {
  DatasetOptions o = tiny(Preset::Sim, 3);
  o.split_val = 0.5;  // sums to 1.4
  try {
    plan_dataset(o);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("split = 0.8,0.5,0.1"), std::string::npos) << e.what();
  }
  o = tiny(Preset::Sim, 0);
  EXPECT_THROW(plan_dataset(o), std::invalid_argument);
  o = tiny(Preset::Sim, 2);
  o.base.camera.hfov_deg = 500;
  EXPECT_THROW(plan_dataset(o), std::invalid_argument);
}

TEST(Dataset, GivenTinyDatasetWhenGeneratedThenReadersReadTheLayoutBackAndBytesDoNotDependOnJobs) {
  const DatasetOptions o = tiny(Preset::Sim, 3);
  const auto plans = plan_dataset(o);
  const fs::path a = fresh_dir("evrace_test_dataset_jobs1");
  const fs::path b = fresh_dir("evrace_test_dataset_jobs2");
  DatasetRun one;
  one.jobs = 1;
  double progress_s = 0;
  one.on_progress = [&](double s) { progress_s += s; };
  const auto ra = generate_recordings(plans, o.duration_s, a, one);
  EXPECT_NEAR(progress_s, 3 * o.duration_s, 1e-9);
  DatasetRun two;
  two.jobs = 2;
  const auto rb = generate_recordings(plans, o.duration_s, b, two);
  ASSERT_EQ(ra.size(), 3u);
  for (size_t i = 0; i < plans.size(); ++i) {
    const fs::path dat = a / plans[i].split / (plans[i].stem + "_td.dat");
    const fs::path npy = a / plans[i].split / (plans[i].stem + "_bbox.npy");
    ASSERT_TRUE(fs::exists(dat)) << dat;
    ASSERT_TRUE(fs::exists(npy)) << npy;
    // SPEC section 6: .dat header, 240 x 180, 8-byte records; boxes readable, times in us.
    auto reader = events::open_reader(dat);
    EXPECT_EQ(reader->info().format, events::FileFormat::Dat);
    EXPECT_EQ(reader->info().resolution, (events::Resolution{240, 180}));
    EXPECT_EQ((reader->info().file_bytes - reader->info().data_offset) % 8, 0u);
    EXPECT_EQ((reader->info().file_bytes - reader->info().data_offset) / 8, ra[i].events);
    const std::string raw = bytes_of(dat);
    EXPECT_EQ(raw.rfind("% ", 0), 0u);
    const size_t data = reader->info().data_offset;
    ASSERT_GE(data, 2u);
    EXPECT_EQ(raw[data - 2], '\0');  // event type 0 (Event2D)
    EXPECT_EQ(raw[data - 1], '\x08');  // event size 8 bytes
    const std::string npy_raw = bytes_of(npy);
    EXPECT_EQ(npy_raw.rfind("\x93NUMPY\x01", 0), 0u);  // .npy version 1
    EXPECT_NE(npy_raw.find("('ts', '<u8')"), std::string::npos);  // the N-AU-DR 33-byte records
    std::vector<events::Event> chunk;
    uint64_t n = 0;
    int64_t last = 0;
    while (reader->read(chunk, 65536)) {
      for (const auto& e : chunk) {
        EXPECT_GE(e.t_ns, last);
        last = e.t_ns;
      }
      n += chunk.size();
    }
    EXPECT_EQ(n, ra[i].events);
    EXPECT_GT(n, 100u);
    const auto boxes = events::read_boxes(npy);
    EXPECT_EQ(boxes.size(), ra[i].boxes);
    for (const auto& box : boxes) EXPECT_LE(box.t_us, 200'000u);
    // Same plan, other thread count: same bytes.
    EXPECT_EQ(bytes_of(dat), bytes_of(b / plans[i].split / (plans[i].stem + "_td.dat")));
    EXPECT_EQ(bytes_of(npy), bytes_of(b / plans[i].split / (plans[i].stem + "_bbox.npy")));
  }
  const std::string manifest = dataset_manifest(o, plans, ra);
  EXPECT_EQ(manifest, dataset_manifest(o, plans, rb));
  const auto j = nlohmann::json::parse(manifest);
  EXPECT_EQ(j["tool_version"], "test");
  EXPECT_EQ(j["preset"], "sim");
  EXPECT_EQ(j["seed"], 11);
  ASSERT_EQ(j["recording_list"].size(), 3u);
  const auto& r0 = j["recording_list"][0];
  EXPECT_EQ(r0["stem"], plans[0].stem);
  EXPECT_EQ(r0["events"], ra[0].events);
  EXPECT_EQ(r0["config"]["seed"], plans[0].config.seed);
  EXPECT_EQ(r0["config"]["events"]["threshold_on"], plans[0].threshold);
  EXPECT_EQ(r0["config"]["camera"]["width"], 240);
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST(Dataset, GivenUnwritableFolderWhenGeneratedThenErrorNamesThePath) {
  const DatasetOptions o = tiny(Preset::Sim, 1);
  const fs::path file = fresh_dir("evrace_test_dataset_blocker");
  { std::ofstream(file) << "x"; }
  try {
    generate_recordings(plan_dataset(o), o.duration_s, file, DatasetRun{});
    FAIL() << "no error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
  }
  fs::remove_all(file);
}

}  // namespace
}  // namespace evrace::sim
