// open_bag(): a rosbag2 folder of split MCAP files, a single .mcap, a truncated .mcap.
#include <gtest/gtest.h>

#include <functional>

#include "bag_test_util.hpp"
#include "evrace/bag/bag_error.hpp"
#include "evrace/bag/bag_reader.hpp"
#include "evrace/bag/mcap_metadata.hpp"
#include "evrace/bag/rosbag2_metadata.hpp"

namespace evrace::bag {
namespace {

using test::TempDir;

std::string error_of(const std::function<void()>& f)
{
  try {
    f();
  } catch (const BagError& e) {
    return e.what();
  }
  return "";
}

TEST(BagReader, GivenARosbag2FolderOfTwoSplitsWhenOpenedThenAllMessagesInOrder)
{
  TempDir dir("folder");
  const auto a = test::write_sample_capture(dir / split_file_name("bag", 0, "mcap"), Compression::Zstd, 30);
  const auto b = test::write_sample_capture(dir / split_file_name("bag", 1, "mcap"), Compression::Lz4, 20);
  const BagMetadata m = metadata_from_mcap_files(dir.path(), {"bag_0.mcap", "bag_1.mcap"});
  EXPECT_EQ(m.message_count, a.messages + b.messages);
  ASSERT_EQ(m.files.size(), 2u);
  EXPECT_EQ(m.files[0].message_count, a.messages);
  EXPECT_EQ(m.files[1].starting_time_ns, test::kSampleT0);
  EXPECT_EQ(m.files[1].duration_ns, 19'000'000u);  // packets 0..19, 1 ms apart
  EXPECT_EQ(m.starting_time_ns, test::kSampleT0);
  EXPECT_EQ(m.duration_ns, 29'000'000u);
  ASSERT_EQ(m.topics_with_message_count.size(), 3u);
  EXPECT_EQ(m.topics_with_message_count[0].topic_metadata.name, test::kEventsTopic);
  EXPECT_EQ(m.topics_with_message_count[0].topic_metadata.type, "event_camera_msgs/msg/EventPacket");
  EXPECT_EQ(m.topics_with_message_count[0].message_count, 50u);
  EXPECT_NE(m.topics_with_message_count[0].topic_metadata.offered_qos_profiles.find("reliability: 2"),
            std::string::npos);
  write_metadata(dir.path(), m);

  auto bag = open_bag(dir.path());
  ASSERT_EQ(bag->topics().size(), 3u);
  BagMessage msg;
  uint64_t n = 0;
  uint64_t events = 0;
  while (bag->next(msg)) {
    if (msg.topic->name == test::kEventsTopic) {
      EXPECT_EQ(msg.topic->type, "event_camera_msgs/msg/EventPacket");
      ++events;
    }
    ++n;
  }
  EXPECT_EQ(n, a.messages + b.messages);
  EXPECT_EQ(events, 50u);
}

TEST(BagReader, GivenATruncatedMcapWhenOpenedThenItIsStreamedUpToTheCut)
{
  TempDir dir("single");
  const auto full = dir / "x.mcap";
  test::write_sample_capture(full, Compression::Zstd, 60, 16 * 1024);
  auto bytes = test::read_bytes(full);
  bytes.resize(bytes.size() / 2);
  test::write_bytes(dir / "cut.mcap", bytes);
  auto bag = open_bag(dir / "cut.mcap");
  BagMessage msg;
  uint64_t n = 0;
  while (bag->next(msg)) ++n;
  EXPECT_GT(n, 0u);
  EXPECT_LT(n, 60u);
}

TEST(BagReader, GivenBadPathsWhenOpenedThenErrorsNameThem)
{
  TempDir dir("bad");
  EXPECT_NE(error_of([&] { open_bag(dir.path()); }).find("metadata.yaml"), std::string::npos);
  EXPECT_NE(error_of([&] { open_bag(dir / "a.txt"); }).find("not a bag"), std::string::npos);
  BagMetadata m;
  m.storage_identifier = "mcap";
  m.relative_file_paths = {"gone_0.mcap"};
  write_metadata(dir.path(), m);
  const std::string e = error_of([&] { open_bag(dir.path()); });
  EXPECT_NE(e.find("gone_0.mcap"), std::string::npos) << e;
  m.storage_identifier = "rosbag_v1";
  write_metadata(dir.path(), m);
  EXPECT_NE(error_of([&] { open_bag(dir.path()); }).find("storage_identifier \"rosbag_v1\""),
            std::string::npos);
}

}  // namespace
}  // namespace evrace::bag
