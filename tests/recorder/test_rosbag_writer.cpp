// RosbagWriter: the rosbag2 folder layout, splitting, metadata.yaml at start/split/close, bad
// folders and a full disk.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstring>
#include <gtest/gtest.h>

#include "bag_test_util.hpp"
#include "evrace/bag/bag_error.hpp"
#include "evrace/bag/bag_reader.hpp"
#include "evrace/bag/mcap_reader.hpp"
#include "evrace/bag/qos_yaml.hpp"
#include "evrace/bag/rosbag2_metadata.hpp"
#include "evrace/recorder/bag_info.hpp"
#include "evrace/recorder/rosbag_writer.hpp"

namespace evrace::recorder {
namespace {

using bag::test::TempDir;
const std::string kQos = bag::offered_qos_yaml({bag::OfferedQos{}});

RosbagWriterOptions options(const std::filesystem::path& folder) {
  RosbagWriterOptions o;
  o.folder = folder;
  o.chunk_size_bytes = 16 * 1024;
  o.sync_chunks = false;
  return o;
}

TEST(RosbagWriter, GivenNewFolder_WhenCreated_ThenPartialMetadataListsTheOpenFileAndTopics) {
  TempDir dir("rw_partial");
  RosbagWriter w(options(dir / "flight"));
  w.add_topic(bag::test::kEventsTopic, "event_camera_msgs/msg/EventPacket", kQos);
  const bag::BagMetadata m = bag::read_metadata(dir / "flight");
  EXPECT_EQ(m.storage_identifier, "mcap");
  ASSERT_EQ(m.relative_file_paths.size(), 1u);
  EXPECT_EQ(m.relative_file_paths[0], "flight_0.mcap");
  ASSERT_EQ(m.topics_with_message_count.size(), 1u);
  EXPECT_EQ(m.topics_with_message_count[0].topic_metadata.offered_qos_profiles, kQos);
  EXPECT_EQ(m.message_count, 0u);
}

TEST(RosbagWriter, GivenMessages_WhenClosed_ThenMetadataCountsAndBytesReadBackUnchanged) {
  TempDir dir("rw_close");
  const auto folder = dir / "bag";
  {
    RosbagWriter w(options(folder));
    const int ev = w.add_topic(bag::test::kEventsTopic, "event_camera_msgs/msg/EventPacket", kQos);
    const int tw = w.add_topic(bag::test::kTwistTopic, "geometry_msgs/msg/TwistStamped", kQos);
    for (int i = 0; i < 50; ++i) {
      w.write(ev, 1000 + uint64_t(i) * 10, 5, bag::test::event_packet_cdr(i));
      if (i % 5 == 0) w.write(tw, 1001 + uint64_t(i) * 10, 6, bag::test::twist_cdr(i));
    }
    w.close();
  }
  const bag::BagMetadata m = bag::read_metadata(folder);
  EXPECT_EQ(m.message_count, 60u);
  EXPECT_EQ(m.starting_time_ns, 1000u);
  EXPECT_EQ(m.duration_ns, 490u);  // last event packet at 1490
  auto reader = bag::open_bag(folder);
  bag::BagMessage msg;
  int events = 0;
  while (reader->next(msg)) {
    if (msg.topic->name == bag::test::kEventsTopic) {
      EXPECT_EQ(msg.data, bag::test::event_packet_cdr(events)) << "packet " << events;
      ++events;
    }
  }
  EXPECT_EQ(events, 50);
}

TEST(RosbagWriter, GivenSizeLimit_WhenWriting_ThenSplitsIntoNumberedFilesAllReadable) {
  TempDir dir("rw_split");
  const auto folder = dir / "split";
  RosbagWriterOptions o = options(folder);
  o.max_file_bytes = 40 * 1024;
  RosbagWriter w(o);
  const int ev = w.add_topic(bag::test::kEventsTopic, "event_camera_msgs/msg/EventPacket", kQos);
  for (int i = 0; i < 200; ++i) w.write(ev, uint64_t(i) * 1000, 0, bag::test::event_packet_cdr(i));
  w.close();
  ASSERT_GE(w.file_count(), 3u);
  const bag::BagMetadata m = bag::read_metadata(folder);
  ASSERT_EQ(m.relative_file_paths.size(), w.file_count());
  EXPECT_EQ(m.relative_file_paths[1], "split_1.mcap");
  uint64_t sum = 0;
  for (const bag::FileInfo& f : m.files) {
    sum += f.message_count;
    bag::McapIndexedReader r(folder / f.path);  // every file has its own summary
    EXPECT_EQ(r.summary().statistics.message_count, f.message_count);
    EXPECT_EQ(r.summary().channels.size(), 1u);
  }
  EXPECT_EQ(sum, 200u);
  EXPECT_EQ(m.message_count, 200u);
}

TEST(RosbagWriter, GivenDurationLimit_WhenWriting_ThenEachFileSpansAtMostTheLimit) {
  TempDir dir("rw_dur");
  const auto folder = dir / "dur";
  RosbagWriterOptions o = options(folder);
  o.max_file_duration_ns = 10'000;
  RosbagWriter w(o);
  const int tw = w.add_topic(bag::test::kTwistTopic, "geometry_msgs/msg/TwistStamped", kQos);
  for (int i = 0; i < 30; ++i) w.write(tw, uint64_t(i) * 1000, 0, bag::test::twist_cdr(i));
  w.close();
  const bag::BagMetadata m = bag::read_metadata(folder);
  ASSERT_EQ(m.files.size(), 3u);
  for (const bag::FileInfo& f : m.files) {
    EXPECT_EQ(f.message_count, 10u);
    EXPECT_LT(f.duration_ns, 10'000u);
  }
}

TEST(RosbagWriter, GivenUnknownType_WhenRecorded_ThenBytesKeptWithEmptySchema) {
  TempDir dir("rw_unknown");
  const auto folder = dir / "u";
  RosbagWriter w(options(folder));
  const int t = w.add_topic("/custom", "my_msgs/msg/Thing", "");
  EXPECT_FALSE(w.known_type(t));
  const std::vector<uint8_t> cdr = {0, 1, 0, 0, 42, 0, 0, 0};
  w.write(t, 7, 7, cdr);
  w.close();
  auto reader = bag::open_bag(folder);
  bag::BagMessage msg;
  ASSERT_TRUE(reader->next(msg));
  EXPECT_EQ(msg.topic->type, "my_msgs/msg/Thing");
  EXPECT_EQ(msg.data, cdr);
}

TEST(RosbagWriter, GivenExistingNonEmptyFolder_WhenCreated_ThenErrorNamesTheFolder) {
  TempDir dir("rw_exists");
  bag::test::write_bytes(dir / "junk", {1});
  try {
    RosbagWriter w(options(dir.path()));
    FAIL() << "expected BagError";
  } catch (const bag::BagError& e) {
    EXPECT_NE(std::string(e.what()).find(dir.path().string()), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not empty"), std::string::npos) << e.what();
  }
}

TEST(RosbagWriter, GivenBadCompressionName_WhenParsed_ThenErrorNamesIt) {
  EXPECT_EQ(parse_compression("lz4"), bag::Compression::Lz4);
  try {
    parse_compression("gzip");
    FAIL();
  } catch (const bag::BagError& e) {
    EXPECT_NE(std::string(e.what()).find("gzip"), std::string::npos);
  }
}

// A file size limit stands in for a full disk (write() fails with EFBIG); the child process
// records until it fails, then recover_bag must give back every chunk finished before the fault.
TEST(RosbagWriter, GivenDiskFullDuringRecording_WhenRecovered_ThenEveryFinishedChunkIsKept) {
  TempDir dir("rw_full");
  const auto folder = dir / "full";
  int fds[2];
  ASSERT_EQ(::pipe(fds), 0);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::close(fds[0]);
    ::signal(SIGXFSZ, SIG_IGN);
    rlimit lim{200 * 1024, 200 * 1024};
    ::setrlimit(RLIMIT_FSIZE, &lim);
    std::string report = "no error";
    uint64_t written = 0;
    try {
      RosbagWriterOptions o = options(folder);
      o.compression = bag::Compression::None;
      RosbagWriter w(o);
      const int ev = w.add_topic(bag::test::kEventsTopic, "event_camera_msgs/msg/EventPacket", kQos);
      for (int i = 0; i < 2000; ++i) {
        w.write(ev, uint64_t(i), 0, bag::test::event_packet_cdr(i));
        ++written;
      }
    } catch (const std::exception& e) {
      report = e.what();
    }
    report = std::to_string(written) + "|" + report;
    (void)!::write(fds[1], report.data(), report.size());
    ::_exit(0);
  }
  ::close(fds[1]);
  std::string report;
  char buf[512];
  ssize_t n;
  while ((n = ::read(fds[0], buf, sizeof buf)) > 0) report.append(buf, size_t(n));
  ::close(fds[0]);
  int status = 0;
  ::waitpid(pid, &status, 0);
  const auto bar = report.find('|');
  ASSERT_NE(bar, std::string::npos) << report;
  const uint64_t accepted = std::stoull(report.substr(0, bar));
  const std::string error = report.substr(bar + 1);
  EXPECT_NE(error.find(std::strerror(EFBIG)), std::string::npos) << error;
  EXPECT_NE(error.find("full_0.mcap"), std::string::npos) << error;
  const RecoverReport r = recover_bag(folder);
  // At most the open chunk (16 KiB of ~1.2 KB packets) is lost.
  EXPECT_GT(r.messages, 0u);
  EXPECT_LE(r.messages, accepted);
  EXPECT_GE(r.messages + 16, accepted);
  const bag::BagMetadata m = bag::read_metadata(folder);
  EXPECT_EQ(m.message_count, r.messages);
  auto reader = bag::open_bag(folder);
  bag::BagMessage msg;
  uint64_t i = 0;
  while (reader->next(msg)) {
    ASSERT_EQ(msg.data, bag::test::event_packet_cdr(int(i))) << i;
    ++i;
  }
  EXPECT_EQ(i, r.messages);
}

TEST(BagInfo, GivenRecordedBag_WhenFormatted_ThenShowsTopicsCountsAndCompression) {
  TempDir dir("info");
  const auto folder = dir / "info";
  {
    RosbagWriterOptions o = options(folder);
    o.compression = bag::Compression::Lz4;
    RosbagWriter w(o);
    const int ev = w.add_topic(bag::test::kEventsTopic, "event_camera_msgs/msg/EventPacket", kQos);
    for (int i = 0; i < 20; ++i) w.write(ev, 1'000'000'000ull + uint64_t(i) * 1'000'000, 0, bag::test::event_packet_cdr(i));
  }
  const std::string text = format_bag_info(read_bag_info(folder));
  EXPECT_NE(text.find("info_0.mcap"), std::string::npos) << text;
  EXPECT_NE(text.find("Messages:          20"), std::string::npos) << text;
  EXPECT_NE(text.find("Duration:          0.019000000s"), std::string::npos) << text;
  EXPECT_NE(text.find("Compression:       lz4"), std::string::npos) << text;
  EXPECT_NE(text.find("Topic: /event_camera/events | Type: event_camera_msgs/msg/EventPacket | Count: 20 | "
                      "Serialization Format: cdr"), std::string::npos) << text;
  // The single file gives the same numbers from its summary.
  const std::string file_text = format_bag_info(read_bag_info(folder / "info_0.mcap"));
  EXPECT_NE(file_text.find("Messages:          20"), std::string::npos) << file_text;
}

TEST(BagInfo, GivenMissingMetadata_WhenInfo_ThenErrorNamesTheFile) {
  TempDir dir("info_missing");
  std::filesystem::create_directories(dir / "empty");
  try {
    read_bag_info(dir / "empty");
    FAIL();
  } catch (const bag::BagError& e) {
    EXPECT_NE(std::string(e.what()).find("metadata.yaml"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace evrace::recorder
