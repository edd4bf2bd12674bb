#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "evrace/events/boxes.hpp"
#include "evrace/events/files.hpp"
#include "evrace/sim/simulator.hpp"

namespace evrace::sim {
namespace {

SimConfig spin_config() {
  SimConfig c;
  c.trajectory.kind = TrajectoryKind::Spin;
  c.trajectory.spin_rate_radps = 1.5;
  c.seed = 21;
  return c;
}

TEST(Simulator, GivenSpinWhenRunThenOrderedEventsAndBoxesAtTheLabelRate) {
  Simulator sim(spin_config());
  std::vector<events::Event> ev;
  std::vector<events::Box> boxes;
  sim.run_until(100'000'000, ev, boxes);  // first chunk: 0.1 s
  sim.run_until(200'000'000, ev, boxes);  // continues
  EXPECT_EQ(sim.time_ns(), 200'000'000);
  EXPECT_EQ(sim.stats().labels, 21u);  // ticks 0, 10, ..., 200 ms
  ASSERT_GT(ev.size(), 10'000u);
  EXPECT_TRUE(std::is_sorted(ev.begin(), ev.end(), [](const auto& a, const auto& b) {
    return a.t_ns < b.t_ns;
  }));
  EXPECT_GT(ev.front().t_ns, 0);
  EXPECT_LE(ev.back().t_ns, 200'000'000);
  for (const auto& b : boxes) {
    EXPECT_EQ(b.t_us % 10'000, 0u);
    EXPECT_GE(b.x, 0);
    EXPECT_LE(b.x + b.w, 240.0f + 1e-3f);
    EXPECT_LE(b.y + b.h, 180.0f + 1e-3f);
  }
  // Adaptive sampling: between the label rate and the maximum rate.
  EXPECT_GE(sim.stats().samples, 21u);
  EXPECT_LE(sim.stats().samples, 1 + 2000 * 0.2 + 21);
}

TEST(Simulator, GivenTicksBetweenSamplesThenBoxesEqualLabelsOfFullRendersAtTheTicks) {
  // The random path's samples rarely land on a 10 ms tick: most ticks take a visibility-only
  // render, and must give the boxes a full render at the tick gives.
  SimConfig c;
  c.seed = 5;
  Simulator sim(c);
  std::vector<events::Event> ev;
  std::vector<events::Box> boxes;
  sim.run_until(300'000'000, ev, boxes);
  EXPECT_EQ(sim.stats().labels, 31u);
  EXPECT_GE(sim.stats().label_renders, 20u);
  Renderer full(build_camera(c.camera), c.render);
  const auto path = build_trajectory(c.trajectory, sim.scene(), c.seed);
  std::vector<events::Box> expected;
  for (int k = 0; k <= 30; ++k) {
    const double t_s = 0.01 * k;
    Frame f;
    full.render(sim.scene(), path->pose_at(t_s), t_s, f);
    const auto b = label_gates(sim.scene(), sim.camera(), camera_pose(path->pose_at(t_s), 0), &f,
                               static_cast<uint64_t>(k) * 10'000, c.labels);
    expected.insert(expected.end(), b.begin(), b.end());
  }
  ASSERT_GT(expected.size(), 10u);
  EXPECT_TRUE(boxes == expected);
}

TEST(Simulator, GivenUnevenCallsWhenRunThenTheSameEventsAndBoxesAsOneCall) {
  SimConfig c;
  c.seed = 8;
  Simulator whole(c), cut(c);
  std::vector<events::Event> ea, eb;
  std::vector<events::Box> ba, bb;
  whole.run_until(120'000'000, ea, ba);
  int64_t t = 0;
  for (const int64_t step : {1'000'000, 7'300'000, 333, 25'000'000, 9'999'667, 16'700'000}) {
    t += step;
    const size_t before = eb.size();
    cut.run_until(t, eb, bb);
    EXPECT_EQ(cut.time_ns(), t);
    for (size_t i = before; i < eb.size(); ++i) ASSERT_LE(eb[i].t_ns, t);
  }
  cut.run_until(120'000'000, eb, bb);
  ASSERT_GT(ea.size(), 1000u);
  EXPECT_TRUE(ea == eb);
  EXPECT_TRUE(ba == bb);
}

TEST(Simulator, GivenSameSeedWhenRunTwiceThenIdenticalEventsAndBoxes) {
  auto run = [](uint64_t seed) {
    SimConfig c = spin_config();
    c.seed = seed;
    Simulator sim(c);
    std::vector<events::Event> ev;
    std::vector<events::Box> boxes;
    sim.run_until(50'000'000, ev, boxes);
    return std::make_pair(ev, boxes);
  };
  const auto a = run(3), b = run(3), c = run(4);
  EXPECT_TRUE(a.first == b.first);
  EXPECT_TRUE(a.second == b.second);
  EXPECT_FALSE(a.first == c.first);
}

TEST(Simulator, GivenRandomPathWhenRecordingWrittenThenEvraceReadersReadItBack) {
  SimConfig c;
  c.seed = 5;
  c.scene.gates_moved = true;
  Simulator sim(c);
  const auto dir = std::filesystem::temp_directory_path() / "evrace_test_sim_recording";
  std::filesystem::create_directories(dir);
  const auto stem = dir / "01-01-2026_00-00-00_1767225600_0.25";
  const RecordingSummary s = write_recording(sim, stem, 0.3);
  EXPECT_EQ(s.events_path.filename(), "01-01-2026_00-00-00_1767225600_0.25_td.dat");
  EXPECT_EQ(s.boxes_path.filename(), "01-01-2026_00-00-00_1767225600_0.25_bbox.npy");

  auto reader = events::open_reader(s.events_path);
  EXPECT_EQ(reader->info().format, events::FileFormat::Dat);
  EXPECT_EQ(reader->info().resolution, (events::Resolution{240, 180}));
  std::vector<events::Event> chunk;
  uint64_t n = 0;
  while (reader->read(chunk, 100000)) n += chunk.size();
  EXPECT_EQ(n, s.events);
  EXPECT_GT(n, 0u);
  const auto boxes = events::read_boxes(s.boxes_path);
  EXPECT_EQ(boxes.size(), s.boxes);
  std::filesystem::remove_all(dir);
}

TEST(Simulator, GivenSpinWhenSampledThenTheFlowBoundSetsTheSampleRate) {
  // Spin about the vertical axis at 1.5 rad/s, fx = fy = 120 px: image motion is 180 px/s at the
  // centre and about 180 * 2.1 px/s in the corners (x = 1, y = 0.75: |(1 + x^2, x y)| = 2.14).
  auto samples_at = [](double px_per_sample) {
    SimConfig c = spin_config();
    c.sampling.flow_px_per_sample = px_per_sample;
    Simulator sim(c);
    std::vector<events::Event> ev;
    std::vector<events::Box> boxes;
    sim.run_until(200'000'000, ev, boxes);
    EXPECT_GE(sim.stats().max_flow_pxps, 180.0 * 1.9);
    EXPECT_LE(sim.stats().max_flow_pxps, 180.0 * 2.2);
    return sim.stats().samples;
  };
  const uint64_t one = samples_at(1.0), two = samples_at(2.0);
  EXPECT_GE(one, static_cast<uint64_t>(0.2 * 180 * 1.9));       // <= 1 px per sample
  EXPECT_LE(one, static_cast<uint64_t>(0.2 * 180 * 2.2) + 22);  // not many more (+ label ticks)
  EXPECT_GE(two, static_cast<uint64_t>(0.2 * 180 * 1.9 / 2.0));
  EXPECT_LT(two, one);
}

TEST(Simulator, GivenBadConfigWhenBuiltThenErrorNamesTheParameter) {
  SimConfig c;
  c.sampling.max_rate_hz = 10;  // below min_rate_hz 100
  try {
    Simulator sim(c);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sampling.max_rate_hz = 10"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace evrace::sim
