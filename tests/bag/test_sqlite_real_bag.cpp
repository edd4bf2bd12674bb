// The real ROS 2 bag (rosbag2 SQLite, event_array_msgs/msg/EventArray, "mono" events) and corrupt
// .db3 files.
#include <gtest/gtest.h>

#include <fastdds/rtps/common/SerializedPayload.h>

#include <functional>

#include "bag_test_util.hpp"
#include "event_camera_msgs/msg/EventPacketPubSubTypes.h"
#include "evrace/bag/bag_error.hpp"
#include "evrace/bag/bag_reader.hpp"
#include "evrace/bag/sqlite_reader.hpp"
#include "evrace/events/codec.hpp"
#include "evrace/msgs/checked_pubsub_type.hpp"

namespace evrace::bag {
namespace {

using test::TempDir;

const std::filesystem::path kRealBag = std::filesystem::path(EVRACE_SHARED_DATA_DIR) / "real/rosbag2_mono_cd";
const std::filesystem::path kRealDb3 = kRealBag / "test_data_mono_cd_0.db3";

bool decode_packet(const std::vector<uint8_t>& cdr, event_camera_msgs::msg::EventPacket& out)
{
  msgs::CheckedPubSubType<event_camera_msgs::msg::EventPacketPubSubType> type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(cdr.size()));
  std::copy(cdr.begin(), cdr.end(), payload.data);
  payload.length = static_cast<uint32_t>(cdr.size());
  return type.deserialize(&payload, &out);
}

std::string error_of(const std::function<void()>& f)
{
  try {
    f();
  } catch (const BagError& e) {
    return e.what();
  }
  return "";
}

TEST(Db3RealBag, GivenTheRealMonoBagWhenReadThenTwoEventArraysOf50MonoEvents)
{
  Db3Reader db(kRealDb3);
  ASSERT_EQ(db.topics().size(), 1u);
  EXPECT_EQ(db.topics()[0].name, "/event_camera/events");
  EXPECT_EQ(db.topics()[0].type, "event_array_msgs/msg/EventArray");
  EXPECT_EQ(db.topics()[0].serialization_format, "cdr");
  EXPECT_EQ(db.message_count(), 2u);

  Db3Message m;
  std::vector<event_camera_msgs::msg::EventPacket> packets;
  std::vector<int64_t> stamps;
  while (db.next(m)) {
    event_camera_msgs::msg::EventPacket p;
    ASSERT_TRUE(decode_packet(m.data, p)) << "row " << m.id;
    packets.push_back(p);
    stamps.push_back(m.timestamp_ns);
  }
  ASSERT_EQ(packets.size(), 2u);
  EXPECT_EQ(stamps, (std::vector<int64_t>{1639872000000000000, 1639872000000050000}));

  const uint64_t first_time_base = packets[0].time_base();
  for (size_t i = 0; i < packets.size(); ++i) {
    SCOPED_TRACE("message " + std::to_string(i));
    const auto& p = packets[i];
    EXPECT_EQ(p.encoding(), "mono");
    auto decoder = events::make_decoder(events::Encoding::Mono, {p.width(), p.height()});
    std::vector<events::Event> ev;
    const events::DecodeStats s = decoder->decode(p.events(), p.time_base(), ev);
    EXPECT_EQ(s.dropped(), 0u);
    EXPECT_EQ(s.bad_words, 0u);
    ASSERT_EQ(ev.size(), 50u);
    int on = 0;
    for (const auto& e : ev) on += e.p;
    EXPECT_EQ(on, 25);
    // Times relative to the first packet's time_base: 0..49000 ns, then 50000..99000 ns.
    const int64_t base = static_cast<int64_t>(first_time_base);
    EXPECT_EQ(ev.front().t_ns - base, static_cast<int64_t>(i) * 50000);
    EXPECT_EQ(ev.back().t_ns - base, static_cast<int64_t>(i) * 50000 + 49000);
    if (i == 0) {
      EXPECT_EQ(ev.front().x, 320);
      EXPECT_EQ(ev.front().y, 240);
      EXPECT_EQ(ev.front().p, 0);
    }
  }
}

TEST(Db3RealBag, GivenTheRealBagFolderWhenOpenedAsABagThenTopicsAndMessagesFromMetadata)
{
  auto bag = open_bag(kRealBag);
  const auto topics = bag->topics();
  ASSERT_EQ(topics.size(), 1u);
  EXPECT_EQ(topics[0].type, "event_array_msgs/msg/EventArray");
  EXPECT_EQ(topics[0].message_count, 2u);
  BagMessage m;
  int n = 0;
  while (bag->next(m)) {
    EXPECT_EQ(m.topic->name, "/event_camera/events");
    EXPECT_EQ(m.log_time_ns, 1639872000000000000ull + uint64_t(n) * 50000);
    ++n;
  }
  EXPECT_EQ(n, 2);
}

TEST(Db3Corrupt, GivenGarbageOrATruncatedDatabaseWhenOpenedThenBagErrorNamingTheFile)
{
  TempDir dir("db3");
  const auto garbage = dir / "garbage.db3";
  std::vector<uint8_t> junk(8192);
  for (size_t i = 0; i < junk.size(); ++i) junk[i] = static_cast<uint8_t>(i * 131 + 7);
  test::write_bytes(garbage, junk);
  const std::string e = error_of([&] {
    Db3Reader db(garbage);
    Db3Message m;
    while (db.next(m)) {}
  });
  EXPECT_NE(e.find(garbage.string()), std::string::npos) << e;

  const auto cut = dir / "cut.db3";
  auto bytes = test::read_bytes(kRealDb3);
  bytes.resize(4096);  // the first page only: tables are gone
  test::write_bytes(cut, bytes);
  const std::string e2 = error_of([&] {
    Db3Reader db(cut);
    Db3Message m;
    while (db.next(m)) {}
  });
  EXPECT_NE(e2.find(cut.string()), std::string::npos) << e2;

  EXPECT_NE(error_of([&] { Db3Reader db(dir / "none.db3"); }).find("no such .db3 file"),
            std::string::npos);
}

}  // namespace
}  // namespace evrace::bag
