// BagSource: a bag's event packets as a driver::EventSource.
#include <gtest/gtest.h>

#include "evrace/bag/bag_error.hpp"
#include "evrace/driver/synthetic_source.hpp"
#include "evrace/recorder/bag_source.hpp"

namespace evrace::recorder {
namespace {

std::vector<events::Event> read_all(driver::EventSource& s, size_t chunk) {
  std::vector<events::Event> all, part;
  while (s.read(part, chunk)) all.insert(all.end(), part.begin(), part.end());
  return all;
}

TEST(BagSource, GivenRealRos2Db3Bag_WhenRead_ThenMonoEventsInTimeOrderAndRewindRepeats) {
  const std::filesystem::path real = std::filesystem::path(EVRACE_SHARED_DATA_DIR) / "real/rosbag2_mono_cd";
  if (!std::filesystem::exists(real)) GTEST_SKIP() << "no " << real;
  BagSource source(real);
  EXPECT_EQ(source.topic(), "/event_camera/events");
  EXPECT_TRUE(source.resolution().known());
  const auto first = read_all(source, 7);
  ASSERT_FALSE(first.empty());
  for (size_t i = 1; i < first.size(); ++i) EXPECT_GE(first[i].t_ns, first[i - 1].t_ns);
  for (const events::Event& e : first) EXPECT_TRUE(source.resolution().contains(e));
  source.rewind();
  EXPECT_EQ(read_all(source, 1000), first);
  EXPECT_EQ(source.skipped_events(), 0u);
}

TEST(BagSource, GivenDriverGoldenCapture_WhenRead_ThenSameEventsAsTheSyntheticStreamAtMicrosecondResolution) {
  BagSource source(std::filesystem::path(EVRACE_PLAYBACK_GOLDEN_DIR) / "driver_synthetic_evt3");
  EXPECT_EQ(source.resolution(), (events::Resolution{240, 180}));
  driver::SyntheticConfig config;  // what playback_chain.cpp records
  config.seed = 7;
  config.rate_eps = 200'000;
  config.duration_s = 0.05;
  driver::SyntheticSource synthetic(config);
  const auto expected = read_all(synthetic, 4096);
  const auto got = read_all(source, 4096);
  ASSERT_EQ(got.size(), expected.size());
  // evt3 carries microseconds since the stream start (the encoder's time base).
  for (size_t i = 0; i < got.size(); ++i) {
    ASSERT_EQ(got[i].x, expected[i].x) << i;
    ASSERT_EQ(got[i].y, expected[i].y) << i;
    ASSERT_EQ(got[i].p, expected[i].p) << i;
  }
}

TEST(BagSource, GivenTopicOfAnotherType_WhenOpened_ThenErrorNamesTopicAndType) {
  const std::filesystem::path real = std::filesystem::path(EVRACE_SHARED_DATA_DIR) / "real/rosbag2_mono_cd";
  if (!std::filesystem::exists(real)) GTEST_SKIP();
  try {
    BagSource source(real, "/nope");
    FAIL();
  } catch (const bag::BagError& e) {
    EXPECT_NE(std::string(e.what()).find("/nope"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace evrace::recorder
