// The driver's "bag" source: BagSource registered with the driver's source registry (as evrace
// drive does) and driven through make_source() and DriverLoop, without DDS.
#include <gtest/gtest.h>

#include <any>
#include <atomic>
#include <filesystem>
#include <memory>

#include "evrace/bag/bag_error.hpp"
#include "evrace/core/params.hpp"
#include "evrace/driver/driver_loop.hpp"
#include "evrace/driver/driver_params.hpp"
#include "evrace/driver/source_registry.hpp"
#include "evrace/recorder/bag_source.hpp"

namespace evrace::recorder {
namespace {

const std::filesystem::path kRealBag =
    std::filesystem::path(EVRACE_SHARED_DATA_DIR) / "real/rosbag2_mono_cd";

class BagDriveSourceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(kRealBag)) GTEST_SKIP() << "no " << kRealBag;
    register_bag_source();  // as `evrace drive` does
  }
  void TearDown() override { driver::unregister_source("bag"); }

  static driver::DriverParams params(const std::vector<std::string>& extra) {
    std::vector<std::string> overrides{"source:=bag", "file:=" + driver::yaml_quote(kRealBag.string()),
                                       "mode:=afap"};
    overrides.insert(overrides.end(), extra.begin(), extra.end());
    return driver::load_driver_params("", overrides);
  }
};

TEST_F(BagDriveSourceTest, GivenTheRealRos2Bag_WhenDrivenThroughMakeSource_ThenAllItsEventsArePacketized) {
  const driver::DriverParams p = params({});
  EXPECT_EQ(std::any_cast<const BagSourceParams&>(p.source_sections.at("bag")).topic,
            "/event_camera/events");
  const std::unique_ptr<driver::EventSource> source = driver::make_source(p);
  EXPECT_TRUE(source->resolution().known());

  driver::SystemClock clock;
  driver::DriverLoop loop(*source, driver::loop_config(p), clock);
  std::atomic<bool> stop{false};
  uint64_t sink_events = 0;
  uint64_t sink_packets = 0;
  EXPECT_TRUE(loop.run(
      [&](driver::Packet& packet, int64_t) {
        sink_events += packet.event_count;
        ++sink_packets;
      },
      stop));
  EXPECT_EQ(loop.counters().events.load(), 100U);
  EXPECT_EQ(sink_events, 100U);
  EXPECT_EQ(loop.counters().packets.load(), sink_packets);
  EXPECT_GT(sink_packets, 0U);
  EXPECT_EQ(loop.counters().dropped_events.load(), 0U);
  EXPECT_EQ(source->skipped_events(), 0U);
}

TEST_F(BagDriveSourceTest, GivenAnEmptyBagTopic_WhenMade_ThenTheFirstEventTopicIsPlayed) {
  const std::unique_ptr<driver::EventSource> source = driver::make_source(params({"bag.topic:=\"\""}));
  const auto* bag = dynamic_cast<const BagSource*>(source.get());
  ASSERT_NE(bag, nullptr);
  EXPECT_EQ(bag->topic(), "/event_camera/events");
}

TEST_F(BagDriveSourceTest, GivenABagTopicNotInTheBag_WhenMade_ThenBagErrorNamesTheTopic) {
  try {
    driver::make_source(params({"bag.topic:=/nope/events"}));
    FAIL() << "made a source for a missing topic";
  } catch (const bag::BagError& e) {
    EXPECT_NE(std::string(e.what()).find("/nope/events"), std::string::npos) << e.what();
  }
}

// bag.topic is the bag source's key (its registered section), checked when the params load.
class BagSourceParamsTest : public ::testing::Test {
 protected:
  void SetUp() override { register_bag_source(); }
  void TearDown() override { driver::unregister_source("bag"); }
};

TEST_F(BagSourceParamsTest, GivenABagTopicWithoutLeadingSlash_WhenLoaded_ThenParamErrorNamesKeyAndValue) {
  try {
    driver::load_driver_params("", {"bag.topic:=event_camera/events"});
    FAIL() << "accepted a topic without a leading /";
  } catch (const core::ParamError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("(no parameter file)"), std::string::npos) << what;
    EXPECT_NE(what.find("bag.topic = 'event_camera/events'"), std::string::npos) << what;
  }
}

TEST_F(BagSourceParamsTest, GivenABagTopicWithAnotherSource_WhenLoaded_ThenItIsAcceptedAndKept) {
  const driver::DriverParams p = driver::load_driver_params("", {"bag.topic:=/cam/events"});
  EXPECT_EQ(p.source, "synthetic");
  EXPECT_EQ(std::any_cast<const BagSourceParams&>(p.source_sections.at("bag")).topic, "/cam/events");
}

TEST_F(BagSourceParamsTest, GivenTheOldBagTopicKey_WhenLoaded_ThenItIsAnUnknownParameter) {
  try {
    driver::load_driver_params("", {"bag_topic:=/cam/events"});
    FAIL() << "accepted bag_topic";
  } catch (const core::ParamError& e) {
    EXPECT_NE(std::string(e.what()).find("unknown parameter 'bag_topic'"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace evrace::recorder
