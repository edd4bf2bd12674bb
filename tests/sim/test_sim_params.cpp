#include <gtest/gtest.h>

#include "evrace/sim/sim_params.hpp"

namespace evrace::sim {
namespace {

TEST(SimParams, GivenTheShippedFileWhenLoadedThenItEqualsTheBuiltInDefaults) {
  const SimConfig c = load_sim_config(EVRACE_SIM_PARAMS_FILE);
  const SimConfig d;
  EXPECT_EQ(c.camera.width, d.camera.width);
  EXPECT_DOUBLE_EQ(c.camera.vfov_deg, d.camera.vfov_deg);
  EXPECT_DOUBLE_EQ(c.events.threshold_on, d.events.threshold_on);
  EXPECT_DOUBLE_EQ(c.events.refractory_s, d.events.refractory_s);
  EXPECT_DOUBLE_EQ(c.events.max_event_rate_eps, d.events.max_event_rate_eps);
  EXPECT_DOUBLE_EQ(c.sampling.max_rate_hz, d.sampling.max_rate_hz);
  EXPECT_EQ(c.scene.layout.count, d.scene.layout.count);
  EXPECT_EQ(c.trajectory.kind, d.trajectory.kind);
  EXPECT_EQ(c.seed, d.seed);
}

TEST(SimParams, GivenOverridesWhenLoadedThenApplied) {
  const SimConfig c = load_sim_config(EVRACE_SIM_PARAMS_FILE,
                                      {"events.threshold_on:=0.3", "trajectory.kind:=spin"});
  EXPECT_DOUBLE_EQ(c.events.threshold_on, 0.3);
  EXPECT_EQ(c.trajectory.kind, TrajectoryKind::Spin);
}

TEST(SimParams, GivenBadValueOrUnknownKeyThenErrorNamesKeyAndValue) {
  try {
    load_sim_config(EVRACE_SIM_PARAMS_FILE, {"events.refractory_s:=3"});
    FAIL() << "no error";
  } catch (const core::ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("sim.events.refractory_s = 3"), std::string::npos)
        << e.what();
  }
  auto f = core::ParamFile::from_string("sim:\n  ros__parameters:\n    events: {treshold_on: 0.2}\n",
                                        "sim", "typo.yaml");
  SimConfig c;
  read_sim_params(f, c);
  EXPECT_THROW(f.finish(), core::ParamError);
}

}  // namespace
}  // namespace evrace::sim
