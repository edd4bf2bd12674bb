// MCAP writer -> streaming and indexed reader, for each chunk compression.
#include <gtest/gtest.h>

#include <algorithm>

#include "bag_test_util.hpp"
#include "crc32.hpp"
#include "evrace/bag/bag_error.hpp"
#include "evrace/bag/mcap_reader.hpp"
#include "evrace/bag/mcap_writer.hpp"
#include "evrace/msgs/schemas.hpp"

namespace evrace::bag {
namespace {

using test::TempDir;

TEST(Crc32, GivenTheCheckStringWhenHashedThenTheIeeeCheckValue)
{
  const std::string s = "123456789";
  const std::vector<uint8_t> b(s.begin(), s.end());
  EXPECT_EQ(crc32(b), 0xCBF43926u);
  Crc32 split;
  split.update(std::span<const uint8_t>(b).first(4));
  Crc32 resumed(split.value());
  resumed.update(std::span<const uint8_t>(b).subspan(4));
  EXPECT_EQ(resumed.value(), 0xCBF43926u);
}

class RoundTrip : public ::testing::TestWithParam<Compression> {};

TEST_P(RoundTrip, GivenASampleCaptureWhenStreamedThenEveryMessageInFileOrderAndCrcsValid)
{
  TempDir dir("rt");
  const auto path = dir / "capture.mcap";
  const test::SampleCapture c = test::write_sample_capture(path, GetParam(), 120);

  McapStreamReader r(path);
  McapMessage m;
  uint64_t n = 0;
  std::vector<uint64_t> per_channel(3, 0);
  while (r.next(m)) {
    ASSERT_LT(m.channel_id, 3);
    ++per_channel[m.channel_id];
    if (m.channel_id == 0) {
      EXPECT_EQ(m.data, test::event_packet_cdr(static_cast<int>(per_channel[0] - 1)));
      EXPECT_EQ(m.sequence, per_channel[0] - 1);
    }
    ++n;
  }
  EXPECT_TRUE(r.end().complete) << r.end().reason;
  EXPECT_EQ(r.end().offset, std::filesystem::file_size(path));
  EXPECT_EQ(n, c.messages);
  EXPECT_EQ(per_channel, c.per_topic);
  EXPECT_EQ(r.header().profile, "ros2");
  ASSERT_EQ(r.schemas().size(), 3u);
  EXPECT_EQ(r.schemas().at(1).name, "event_camera_msgs/msg/EventPacket");
  EXPECT_EQ(r.schemas().at(1).encoding, "ros2msg");
  EXPECT_EQ(r.schemas().at(1).data, msgs::ros2msg_schema("event_camera_msgs/msg/EventPacket"));
  EXPECT_EQ(r.channels().at(0).topic, test::kEventsTopic);
  EXPECT_EQ(r.channels().at(0).message_encoding, "cdr");
  EXPECT_NE(r.channels().at(0).metadata.at("offered_qos_profiles").find("reliability: 2"),
            std::string::npos);
  ASSERT_TRUE(r.summary_statistics().has_value());
  EXPECT_EQ(r.summary_statistics()->message_count, c.messages);
  EXPECT_GT(r.chunk_message_ends().size(), 2u);  // the sample spans several chunks
  EXPECT_EQ(r.first_chunk_compression().value(), compression_name(GetParam()));
}

TEST_P(RoundTrip, GivenASampleCaptureWhenReadIndexedThenSummaryCountsAndTimeOrder)
{
  TempDir dir("idx");
  const auto path = dir / "capture.mcap";
  const test::SampleCapture c = test::write_sample_capture(path, GetParam(), 120);

  McapIndexedReader r(path);
  const McapSummary& s = r.summary();
  EXPECT_EQ(s.header.profile, "ros2");
  EXPECT_EQ(s.statistics.message_count, c.messages);
  EXPECT_EQ(s.statistics.schema_count, 3);
  EXPECT_EQ(s.statistics.channel_count, 3u);
  EXPECT_EQ(s.statistics.chunk_count, s.chunk_indexes.size());
  EXPECT_EQ(s.statistics.message_start_time_ns, test::kSampleT0);
  // The last message is packet 119 (twists at 115.6 ms and detections at 110.5 ms come before).
  EXPECT_EQ(s.statistics.message_end_time_ns, test::kSampleT0 + 119'000'000);
  EXPECT_EQ(s.statistics.channel_message_counts.at(1), c.per_topic[1]);
  for (const McapChunkIndex& ci : s.chunk_indexes) {
    EXPECT_EQ(ci.compression, compression_name(GetParam()));
    EXPECT_FALSE(ci.message_index_offsets.empty());
    EXPECT_LE(ci.message_start_time_ns, ci.message_end_time_ns);
  }

  auto cursor = r.messages();
  McapMessage m;
  uint64_t n = 0;
  uint64_t last = 0;
  while (cursor.next(m)) {
    EXPECT_GE(m.log_time_ns, last);
    last = m.log_time_ns;
    ++n;
  }
  EXPECT_EQ(n, c.messages);
}

TEST_P(RoundTrip, GivenATopicFilterAndTimeRangeWhenReadIndexedThenOnlyThoseMessages)
{
  TempDir dir("filter");
  const auto path = dir / "capture.mcap";
  test::write_sample_capture(path, GetParam(), 120);
  McapIndexedReader r(path);
  McapReadFilter f;
  f.topics = {test::kDetectionsTopic};
  f.start_time_ns = test::kSampleT0 + 20'000'000;  // packets 20.. (detections at 20.5, 30.5, ...)
  f.end_time_ns = test::kSampleT0 + 60'500'000;    // exclusive: 60.5 ms is left out
  auto cursor = r.messages(f);
  McapMessage m;
  std::vector<uint64_t> times;
  while (cursor.next(m)) {
    EXPECT_EQ(m.channel_id, 1);
    times.push_back((m.log_time_ns - test::kSampleT0) / 100'000);
  }
  EXPECT_EQ(times, (std::vector<uint64_t>{205, 305, 405, 505}));
}

INSTANTIATE_TEST_SUITE_P(Compressions, RoundTrip,
                         ::testing::Values(Compression::None, Compression::Zstd, Compression::Lz4),
                         [](const auto& param_info) {
                           const Compression c = param_info.param;
                           return std::string(c == Compression::None ? "none" : compression_name(c));
                         });

TEST(McapWriter, GivenMessagesOutOfTimeOrderAcrossChunksWhenReadIndexedThenLogTimeOrder)
{
  TempDir dir("order");
  const auto path = dir / "order.mcap";
  {
    McapWriterOptions o;
    o.sync_chunks = false;
    McapWriter w(path, o);
    const uint16_t ch = w.add_channel(w.add_ros2_schema("geometry_msgs/msg/TwistStamped"), "/a", "cdr");
    // Chunk 1 holds times 10, 30; chunk 2 holds 20, 40 (overlapping ranges); chunk 3 holds 5.
    for (uint64_t t : {30u, 10u}) w.write(ch, t, t, test::twist_cdr(static_cast<int>(t)));
    w.flush_chunk();
    for (uint64_t t : {20u, 40u}) w.write(ch, t, t, test::twist_cdr(static_cast<int>(t)));
    w.flush_chunk();
    w.write(ch, 5, 5, test::twist_cdr(5));
    w.close();
  }
  McapIndexedReader r(path);
  ASSERT_EQ(r.summary().chunk_indexes.size(), 3u);
  auto cursor = r.messages();
  McapMessage m;
  std::vector<uint64_t> times;
  while (cursor.next(m)) {
    times.push_back(m.log_time_ns);
    EXPECT_EQ(m.data, test::twist_cdr(static_cast<int>(m.log_time_ns)));
  }
  EXPECT_EQ(times, (std::vector<uint64_t>{5, 10, 20, 30, 40}));
}

TEST(McapWriter, GivenTheSameInputTwiceWhenWrittenThenTheFilesAreBitIdentical)
{
  TempDir dir("det");
  test::write_sample_capture(dir / "a.mcap", Compression::Zstd, 50);
  test::write_sample_capture(dir / "b.mcap", Compression::Zstd, 50);
  EXPECT_EQ(test::read_bytes(dir / "a.mcap"), test::read_bytes(dir / "b.mcap"));
}

TEST(McapWriter, GivenAFinishedFileWhenInspectedThenMagicAtBothEndsAndFooterPointsAtTheSummary)
{
  TempDir dir("layout");
  const auto path = dir / "x.mcap";
  test::write_sample_capture(path, Compression::Lz4, 10);
  const auto b = test::read_bytes(path);
  ASSERT_GT(b.size(), 16u + 29u);
  EXPECT_TRUE(std::equal(kMcapMagic.begin(), kMcapMagic.end(), b.begin()));
  EXPECT_TRUE(std::equal(kMcapMagic.begin(), kMcapMagic.end(), b.end() - 8));
  const size_t footer = b.size() - 8 - 29;
  EXPECT_EQ(b[footer], static_cast<uint8_t>(Opcode::Footer));
  uint64_t summary_start = 0;
  for (int i = 0; i < 8; ++i) summary_start |= uint64_t{b[footer + 9 + i]} << (8 * i);
  ASSERT_LT(summary_start, footer);
  EXPECT_EQ(b[summary_start], static_cast<uint8_t>(Opcode::Schema));
  // The record before the summary is DataEnd (opcode, length 4, crc).
  EXPECT_EQ(b[summary_start - 13], static_cast<uint8_t>(Opcode::DataEnd));
  EXPECT_EQ(b[8], static_cast<uint8_t>(Opcode::Header));
}

TEST(McapWriter, GivenAnUnknownRosTypeWhenAddedThenBagErrorNamingTheType)
{
  TempDir dir("unk");
  McapWriter w(dir / "u.mcap");
  try {
    w.add_ros2_schema("nope_msgs/msg/Nothing");
    FAIL() << "expected BagError";
  } catch (const BagError& e) {
    EXPECT_NE(std::string(e.what()).find("nope_msgs/msg/Nothing"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace evrace::bag
