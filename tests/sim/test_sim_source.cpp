#include <gtest/gtest.h>

#include <span>
#include <vector>

#include "evrace/core/params.hpp"
#include "evrace/driver/driver_params.hpp"
#include "evrace/driver/source_registry.hpp"
#include "evrace/sim/sim_source.hpp"

namespace evrace::sim {
namespace {

SimConfig spin() {
  SimConfig c;
  c.trajectory.kind = TrajectoryKind::Spin;
  c.trajectory.spin_rate_radps = 1.5;
  c.seed = 7;
  return c;
}

std::vector<events::Event> drain(driver::EventSource& s, size_t max_events) {
  std::vector<events::Event> all, chunk;
  while (s.read(chunk, max_events)) {
    EXPECT_LE(chunk.size(), max_events);
    all.insert(all.end(), chunk.begin(), chunk.end());
  }
  EXPECT_TRUE(chunk.empty());
  return all;
}

TEST(SimSource, GivenConfigWhenStreamedThenSameEventsAsTheSimulator) {
  SimSource source(spin(), 0.1);
  EXPECT_EQ(source.resolution(), (events::Resolution{240, 180}));
  const auto streamed = drain(source, 5000);
  Simulator sim(spin());
  std::vector<events::Event> direct;
  std::vector<events::Box> boxes;
  sim.run_until(100'000'000, direct, boxes);
  ASSERT_GT(direct.size(), 1000u);
  EXPECT_TRUE(streamed == direct);
}

TEST(SimSource, GivenRewindWhenStreamedAgainThenTheSamePass) {
  SimSource source(spin(), 0.05);
  const auto first = drain(source, 777);
  source.rewind();
  const auto second = drain(source, 100000);
  ASSERT_FALSE(first.empty());
  EXPECT_TRUE(first == second);
  EXPECT_NE(source.name().find("seed 7"), std::string::npos) << source.name();
}

TEST(SimSource, GivenChunkObserverWhenStreamedThenItSeesTheSimulatorsEventsAndBoxes) {
  SimSource source(spin(), 0.1);
  std::vector<events::Event> observed_events;
  std::vector<events::Box> observed_boxes;
  std::vector<int64_t> ends;
  source.set_chunk_observer([&](std::span<const events::Event> e, std::span<const events::Box> b,
                                int64_t t_end_ns) {
    observed_events.insert(observed_events.end(), e.begin(), e.end());
    observed_boxes.insert(observed_boxes.end(), b.begin(), b.end());
    ends.push_back(t_end_ns);
  });
  const auto streamed = drain(source, 3000);
  Simulator sim(spin());
  std::vector<events::Event> direct;
  std::vector<events::Box> boxes;
  sim.run_until(100'000'000, direct, boxes);
  ASSERT_FALSE(boxes.empty());
  EXPECT_TRUE(observed_events == streamed);
  EXPECT_TRUE(observed_boxes == boxes);
  ASSERT_EQ(ends.size(), 10u);  // 10 ms chunks
  EXPECT_EQ(ends.front(), 10'000'000);
  EXPECT_EQ(ends.back(), 100'000'000);
}

TEST(SimSource, GivenDriverParamsWhenRegisteredThenMakeSourceBuildsTheSimulator) {
  register_sim_source();
  const driver::DriverParams p =
      driver::load_driver_params("", {"source:=sim", "sim.duration_s:=0.02", "sim.seed:=9"});
  EXPECT_EQ(p.sim.seed, 9);
  auto source = driver::make_source(p);
  EXPECT_NE(source->name().find("seed 9"), std::string::npos) << source->name();
  std::vector<events::Event> chunk;
  EXPECT_TRUE(source->read(chunk, 100000));
  EXPECT_THROW(driver::load_driver_params("", {"source:=sim", "sim.duration_s:=-1"}),
               core::ParamError);
  driver::unregister_source("sim");
}

TEST(SimSource, GivenBadDurationWhenBuiltThenErrorNamesIt) {
  try {
    SimSource source(spin(), 0);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("duration_s = 0"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace evrace::sim
