// Playback tests of the driver: its capture compared with the committed golden capture, the
// player -> recorder round trip, and the harness's own failure reports.
#include <unistd.h>

#include <gtest/gtest.h>

#include "bag_test_util.hpp"
#include "capture_compare.hpp"
#include "evrace/bag/bag_reader.hpp"
#include "evrace/bag/rosbag2_metadata.hpp"
#include "evrace/recorder/rosbag_writer.hpp"
#include "playback_chain.hpp"

namespace evrace::playback {
namespace {

using bag::test::TempDir;
const std::filesystem::path kGolden = std::filesystem::path(EVRACE_PLAYBACK_GOLDEN_DIR) / "driver_synthetic_evt3";

core::ParticipantOptions participant() {
  core::ParticipantOptions o;
  o.node_name = "playback_test";
  o.domain_id = 1 + static_cast<int>(::getpid() % 230);
  o.profiles_file = EVRACE_QOS_FILE;
  return o;
}

class Playback : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { core::set_intraprocess_delivery(false); }
  static void TearDownTestSuite() { core::set_intraprocess_delivery(true); }
};

TEST_F(Playback, GivenDriverSyntheticStream_WhenRecordedAfap_ThenEqualsGoldenCapture) {
  TempDir dir("pb_driver");
  const uint64_t n = record_driver_capture(dir / "out", participant());
  EXPECT_EQ(n, 50u);  // 50 ms of 1 ms packets
  // header.stamp is host time: not compared; everything else exactly.
  const Comparison c = compare_captures(dir / "out", kGolden);
  EXPECT_TRUE(c.equal) << c.first_difference;
  EXPECT_EQ(c.messages_compared, 50u);
}

TEST_F(Playback, GivenGoldenCapture_WhenPlayedAndRecordedAgain_ThenEveryFieldIncludingStampsIsEqual) {
  TempDir dir("pb_replay");
  EXPECT_EQ(replay_capture(kGolden, dir / "replayed", participant()), 50u);
  FieldTolerances exact;
  exact.stamp_ns = 0;
  const Comparison c = compare_captures(dir / "replayed", kGolden, exact);
  EXPECT_TRUE(c.equal) << c.first_difference;
}

// Copies the golden capture, changing message `index` with `edit`.
void write_edited(const std::filesystem::path& out, int index, const std::function<void(std::vector<uint8_t>&)>& edit,
                  bool drop_last = false) {
  auto reader = bag::open_bag(kGolden);
  const auto topics = reader->topics();
  recorder::RosbagWriterOptions o;
  o.folder = out;
  o.sync_chunks = false;
  recorder::RosbagWriter w(o);
  const int t = w.add_topic(topics.at(0).name, topics.at(0).type, topics.at(0).offered_qos_profiles);
  std::vector<bag::BagMessage> all;
  bag::BagMessage msg;
  while (reader->next(msg)) all.push_back(msg);
  if (drop_last) all.pop_back();
  for (size_t i = 0; i < all.size(); ++i) {
    if (int(i) == index) edit(all[i].data);
    w.write(t, all[i].log_time_ns, all[i].log_time_ns, all[i].data);
  }
  w.close();
}

TEST(PlaybackHarness, GivenOneFlippedEventByte_WhenCompared_ThenFirstDifferenceNamesMessageAndEvent) {
  TempDir dir("pb_flip");
  // The last byte of message 3's events: an evt3 word's high byte (type nibble + data).
  write_edited(dir / "edited", 3, [](std::vector<uint8_t>& d) {
    size_t k = d.size() - 1;
    while (d[k] == 0) --k;  // skip the RTPS padding
    d[k] ^= 0x01;
  });
  const Comparison c = compare_captures(dir / "edited", kGolden);
  EXPECT_FALSE(c.equal);
  EXPECT_NE(c.first_difference.find("message 3"), std::string::npos) << c.first_difference;
  EXPECT_NE(c.first_difference.find("events"), std::string::npos) << c.first_difference;
  EXPECT_EQ(c.messages_compared, 3u);
}

TEST(PlaybackHarness, GivenMissingLastMessage_WhenCompared_ThenCountDifferenceReported) {
  TempDir dir("pb_short");
  write_edited(dir / "short", -1, [](std::vector<uint8_t>&) {}, /*drop_last=*/true);
  const Comparison c = compare_captures(dir / "short", kGolden);
  EXPECT_FALSE(c.equal);
  EXPECT_NE(c.first_difference.find("49 messages vs 50"), std::string::npos) << c.first_difference;
}

TEST(PlaybackHarness, GivenStampShift_WhenComparedWithAndWithoutTolerance_ThenOnlyTheStrictOneFails) {
  TempDir dir("pb_stamp");
  // header.stamp.nanosec is at CDR offset 8 (after 4 bytes encapsulation and 4 bytes sec).
  write_edited(dir / "shifted", 0, [](std::vector<uint8_t>& d) { d[8] = static_cast<uint8_t>(d[8] + 5); });
  FieldTolerances strict;
  strict.stamp_ns = 0;
  FieldTolerances loose;
  loose.stamp_ns = 1000;
  const Comparison s = compare_captures(dir / "shifted", kGolden, strict);
  EXPECT_FALSE(s.equal);
  EXPECT_NE(s.first_difference.find("header.stamp"), std::string::npos) << s.first_difference;
  EXPECT_TRUE(compare_captures(dir / "shifted", kGolden, loose).equal);
}

}  // namespace
}  // namespace evrace::playback
