#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "evrace/core/params.hpp"
#include "evrace/driver/driver_params.hpp"
#include "params_test_util.hpp"

#ifndef EVRACE_SOURCE_DIR
#error "EVRACE_SOURCE_DIR must point at the repository root"
#endif

namespace evrace::driver {
namespace {

using test::error_of;
using test::from_yaml;

// The driver's own part of params/driver.yaml: what `evrace params driver` writes with no source
// registered (test_driver links no source; tests/tools checks the shipped file with bag and sim).
core::ParamFile generated_file() {
  return core::ParamFile::from_string(driver_params_yaml(), "driver", "generated.yaml");
}

TEST(DriverParams, GivenTheGeneratedParamsFile_WhenLoaded_ThenItEqualsTheStructDefaults) {
  core::ParamFile file = generated_file();
  const DriverParams loaded = load_driver_params(file);
  const DriverParams defaults;
  EXPECT_EQ(loaded.source, defaults.source);
  EXPECT_EQ(loaded.file, defaults.file);
  EXPECT_EQ(loaded.mode, defaults.mode);
  EXPECT_EQ(loaded.period_us, defaults.period_us);
  EXPECT_EQ(loaded.events_per_packet, defaults.events_per_packet);
  EXPECT_EQ(loaded.encoding, defaults.encoding);
  EXPECT_EQ(loaded.topic, defaults.topic);
  EXPECT_EQ(loaded.frame_id, defaults.frame_id);
  EXPECT_EQ(loaded.loop, defaults.loop);
  EXPECT_DOUBLE_EQ(loaded.synthetic.rate_eps, defaults.synthetic.rate_eps);
  EXPECT_EQ(loaded.synthetic.seed, defaults.synthetic.seed);
  EXPECT_TRUE(loaded.source_sections.empty());
}

TEST(DriverParams, GivenTheShippedParamsFile_WhenItsSourcesAreNotRegistered_ThenTheErrorSaysSo) {
  try {
    load_driver_params(std::string(EVRACE_SOURCE_DIR) + "/params/driver.yaml", {});
    FAIL() << "loaded bag.* and sim.* keys with neither source registered";
  } catch (const core::ParamError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'bag.topic'"), std::string::npos) << what;
    EXPECT_NE(what.find("'bag' is not a registered event source"), std::string::npos) << what;
  }
}

TEST(DriverParams, GivenValidValues_WhenLoaded_ThenTheyReachTheLoopConfig) {
  const DriverParams p = from_yaml(
      "    source: file\n    file: rec_td.dat\n    mode: rate\n    rate: 2.5\n    loop: true\n"
      "    period_us: 0\n    events_per_packet: 5000\n    encoding: mono\n"
      "    synthetic: {rate_eps: 2.0e6, seed: 7}\n");
  const DriverLoopConfig c = loop_config(p);
  EXPECT_EQ(c.mode, PaceMode::Scaled);
  EXPECT_DOUBLE_EQ(c.rate, 2.5);
  EXPECT_TRUE(c.loop);
  EXPECT_EQ(c.packets.period_ns, 0);
  EXPECT_EQ(c.packets.events_per_packet, 5000U);
  EXPECT_EQ(c.packets.encoding, events::Encoding::Mono);
  EXPECT_EQ(p.synthetic.seed, 7U);
  EXPECT_DOUBLE_EQ(p.synthetic.rate_eps, 2.0e6);
}

TEST(DriverParams, GivenAnUnknownKey_WhenLoaded_ThenTheErrorNamesFileAndKey) {
  const std::string e = error_of("    perod_us: 500\n");
  EXPECT_NE(e.find("test_driver.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("perod_us"), std::string::npos) << e;
}

TEST(DriverParams, GivenAWrongType_WhenLoaded_ThenTheErrorNamesKeyAndValue) {
  const std::string e = error_of("    loop: sometimes\n");
  EXPECT_NE(e.find("loop"), std::string::npos) << e;
  EXPECT_NE(e.find("sometimes"), std::string::npos) << e;
}

TEST(DriverParams, GivenOutOfRangeOrUnknownChoices_WhenLoaded_ThenErrorsNameTheValue) {
  EXPECT_NE(error_of("    rate: 0\n").find("rate"), std::string::npos);
  EXPECT_NE(error_of("    encoding: libcaer\n").find("libcaer"), std::string::npos);
  EXPECT_NE(error_of("    mode: warp\n").find("warp"), std::string::npos);
  EXPECT_NE(error_of("    synthetic: {rate_eps: 5}\n").find("synthetic.rate_eps"), std::string::npos);
}

TEST(DriverParams, GivenConflictingCombinations_WhenLoaded_ThenTheErrorExplains) {
  const std::string both = error_of("    events_per_packet: 100\n");  // period_us stays 1000
  EXPECT_NE(both.find("exactly one of period_us (1000) and events_per_packet (100)"),
            std::string::npos)
      << both;
  EXPECT_NE(error_of("    source: file\n").find("set file"), std::string::npos);
  EXPECT_NE(error_of("    topic: rt/event_camera/events\n").find("rt/"), std::string::npos);
  EXPECT_NE(error_of("    sensor_width: 240\n").find("sensor_height"), std::string::npos);
}

TEST(DriverParams, GivenCliOverrides_WhenLoaded_ThenTheyWinOverTheFile) {
  core::ParamFile file = generated_file();
  file.apply_overrides({"source:=file", "file:=" + yaml_quote("/tmp/a b \"c\".dat"), "mode:=afap"});
  const DriverParams p = load_driver_params(file);
  EXPECT_EQ(p.source, "file");
  EXPECT_EQ(p.file, "/tmp/a b \"c\".dat");
  EXPECT_EQ(p.mode, "afap");
}

TEST(DriverParams, GivenAMissingParamsFile_WhenLoaded_ThenTheErrorNamesIt) {
  try {
    load_driver_params("/nonexistent/driver.yaml", {});
    FAIL() << "expected ParamError";
  } catch (const core::ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/driver.yaml"), std::string::npos);
  }
}

}  // namespace
}  // namespace evrace::driver
