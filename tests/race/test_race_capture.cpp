// Recorded-capture playback of the stack (the design card's test style): the golden capture of a
// lockstep one-gate flight (tests/race/golden/one_gate_oracle, made by
//   evrace race --track random:3:1 --gates oracle --capture tests/race/golden/one_gate_oracle
// ) played into the planner, the control law and the offboard link reproduces every recorded
// /fmu/in/* message byte for byte; a capture made now replays the same way; a changed gain or a
// damaged capture is caught.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "evrace/bag/bag_error.hpp"
#include "evrace/flightsim/track.hpp"
#include "evrace/race/race_capture.hpp"
#include "evrace/race/race_runner.hpp"

namespace evrace::race {
namespace {

namespace fs = std::filesystem;

const fs::path kGolden = fs::path(EVRACE_RACE_GOLDEN_DIR) / "one_gate_oracle";

// What `evrace race --track random:3:1 --gates oracle` flies.
RaceConfig golden_config() {
  RaceConfig c;
  c.track = flightsim::track_by_name("random:3:1");
  return c;
}

fs::path temp_dir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("evrace_capture_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(p);
  return p;
}

TEST(RaceCapture, GivenTheGoldenCapture_WhenReplayedIntoTheStack_ThenEverySetpointAndCommandIsReproduced) {
  const ReplayResult r = replay_capture(kGolden, race_stack_config(golden_config()));
  EXPECT_TRUE(r.equal) << r.first_difference;
  EXPECT_EQ(r.detections, 261u);
  EXPECT_EQ(r.ticks, 357u);
  EXPECT_EQ(r.outputs_compared, 2u * 357u + 2u);  // heartbeat + setpoint per tick, mode and arm
}

TEST(RaceCapture, GivenACaptureMadeNow_WhenReplayed_ThenEqualAndTheFlightIsTheGoldenOne) {
  const fs::path dir = temp_dir("now");
  OracleGates oracle;
  BagCapture capture(dir);
  const RaceResult flown = run_race(golden_config(), oracle, {}, &capture);
  capture.close();
  EXPECT_EQ(flown.end, RaceEnd::Finished) << flown.reason;
  const ReplayResult now = replay_capture(dir, race_stack_config(golden_config()));
  EXPECT_TRUE(now.equal) << now.first_difference;
  const ReplayResult golden = replay_capture(kGolden, race_stack_config(golden_config()));
  EXPECT_EQ(now.ticks, golden.ticks) << "the lockstep flight changed: regenerate the golden capture "
                                        "(command at the top of this file) if that is intended";
  EXPECT_EQ(now.detections, golden.detections);
  fs::remove_all(dir);
}

TEST(RaceCapture, GivenAnotherLateralGain_WhenTheGoldenIsReplayed_ThenTheFirstDifferingSetpointIsNamed) {
  StackConfig config = race_stack_config(golden_config());
  config.control.k_lat *= 1.5;
  const ReplayResult r = replay_capture(kGolden, config);
  EXPECT_FALSE(r.equal);
  EXPECT_NE(r.first_difference.find("/fmu/in/trajectory_setpoint"), std::string::npos) << r.first_difference;
}

TEST(RaceCapture, GivenATruncatedCapture_WhenReplayed_ThenAnErrorNamesTheFile) {
  const fs::path dir = temp_dir("truncated");
  fs::create_directories(dir);
  const fs::path mcap = kGolden / "one_gate_oracle_0.mcap";
  std::ifstream in(mcap, std::ios::binary);
  std::vector<char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  bytes.resize(bytes.size() / 2);
  const fs::path cut = dir / "cut.mcap";
  std::ofstream(cut, std::ios::binary).write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  try {
    (void)replay_capture(cut, race_stack_config(golden_config()));
    ADD_FAILURE() << "a truncated capture replayed without an error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("cut.mcap"), std::string::npos) << e.what();
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace evrace::race
