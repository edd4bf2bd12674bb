#include <gtest/gtest.h>

#include <any>
#include <span>
#include <string>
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

// Registers "sim" as `evrace drive` does, and removes it again after the test.
class SimDriveSourceTest : public ::testing::Test {
 protected:
  void SetUp() override { register_sim_source(); }
  void TearDown() override { driver::unregister_source("sim"); }
};

const SimSourceParams& sim_section(const driver::DriverParams& p) {
  return std::any_cast<const SimSourceParams&>(p.source_sections.at("sim"));
}

TEST_F(SimDriveSourceTest, GivenDriverParamsWhenRegisteredThenMakeSourceBuildsTheSimulator) {
  const driver::DriverParams p =
      driver::load_driver_params("", {"source:=sim", "sim.duration_s:=0.02", "sim.seed:=9"});
  EXPECT_EQ(sim_section(p).seed, 9);
  EXPECT_DOUBLE_EQ(sim_section(p).duration_s, 0.02);
  auto source = driver::make_source(p);
  EXPECT_NE(source->name().find("seed 9"), std::string::npos) << source->name();
  EXPECT_NE(source->name().find("0.02 s per pass"), std::string::npos) << source->name();
  std::vector<events::Event> chunk;
  EXPECT_TRUE(source->read(chunk, 100000));
}

TEST_F(SimDriveSourceTest, GivenAnOutOfRangeSimKeyWhenLoadedThenTheErrorNamesKeyAndValue) {
  try {
    driver::load_driver_params("", {"source:=sim", "sim.duration_s:=-1"});
    FAIL() << "no error";
  } catch (const core::ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("sim.duration_s = -1 is out of range"), std::string::npos)
        << e.what();
  }
}

TEST_F(SimDriveSourceTest, GivenSimKeysWithAnotherSourceWhenLoadedThenTheyAreAccepted) {
  const driver::DriverParams p = driver::load_driver_params("", {"sim.seed:=4"});
  EXPECT_EQ(p.source, "synthetic");
  EXPECT_EQ(sim_section(p).seed, 4);
  EXPECT_DOUBLE_EQ(sim_section(p).duration_s, SimSourceParams{}.duration_s);
}

TEST_F(SimDriveSourceTest, GivenTheDriversDocsThenTheSimSectionIsListed) {
  const std::string yaml = driver::driver_params_yaml();
  EXPECT_NE(yaml.find("sim:"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("duration_s: 60.0"), std::string::npos) << yaml;
  EXPECT_NE(driver::driver_params_markdown().find("| `sim.seed` | `-1` |"), std::string::npos);
}

TEST(SimSource, GivenSimKeysWhenTheSourceIsNotRegisteredThenTheErrorNamesTheKey) {
  try {
    driver::load_driver_params("", {"sim.seed:=4"});
    FAIL() << "no error";
  } catch (const core::ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("'sim.seed': 'sim' is not a registered event source"),
              std::string::npos)
        << e.what();
  }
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
