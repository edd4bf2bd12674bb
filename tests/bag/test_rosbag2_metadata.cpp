// metadata.yaml (rosbag2_bagfile_information) and offered_qos_profiles texts.
#include <gtest/gtest.h>

#include <fstream>
#include <functional>
#include <regex>

#include "bag_test_util.hpp"
#include "evrace/bag/bag_error.hpp"
#include "evrace/bag/qos_yaml.hpp"
#include "evrace/bag/rosbag2_metadata.hpp"

namespace evrace::bag {
namespace {

using test::TempDir;

const std::filesystem::path kRealBag = std::filesystem::path(EVRACE_SHARED_DATA_DIR) / "real/rosbag2_mono_cd";

std::string error_of(const std::function<void()>& f)
{
  try {
    f();
  } catch (const BagError& e) {
    return e.what();
  }
  return "";
}

BagMetadata sample_metadata()
{
  BagMetadata m;
  m.storage_identifier = "mcap";
  m.relative_file_paths = {split_file_name("flight", 0, "mcap"), split_file_name("flight", 1, "mcap")};
  m.duration_ns = 2'500'000'000;
  m.starting_time_ns = 1'700'000'000'123'456'789ull;
  m.message_count = 3;
  TopicInfo t;
  t.topic_metadata = {"/event_camera/events", "event_camera_msgs/msg/EventPacket", "cdr",
                      offered_qos_yaml({OfferedQos{History::KeepLast, 5, Reliability::BestEffort,
                                                   Durability::Volatile}})};
  t.message_count = 3;
  m.topics_with_message_count = {t};
  m.files = {FileInfo{"flight_0.mcap", m.starting_time_ns, 1'000'000'000, 2},
             FileInfo{"flight_1.mcap", m.starting_time_ns + 2'000'000'000, 500'000'000, 1}};
  return m;
}

TEST(Rosbag2Metadata, GivenSplitNamesWhenBuiltThenBagNameUnderscoreIndex)
{
  EXPECT_EQ(split_file_name("flight", 0, "mcap"), "flight_0.mcap");
  EXPECT_EQ(split_file_name("flight", 12, "db3"), "flight_12.db3");
}

TEST(Rosbag2Metadata, GivenVersion5MetadataWhenWrittenAndReadThenEveryFieldSurvives)
{
  TempDir dir("meta");
  const BagMetadata m = sample_metadata();
  write_metadata(dir.path(), m);
  const BagMetadata r = read_metadata(dir.path());
  EXPECT_EQ(r.version, 5);
  EXPECT_EQ(r.storage_identifier, "mcap");
  EXPECT_EQ(r.relative_file_paths, m.relative_file_paths);
  EXPECT_EQ(r.duration_ns, m.duration_ns);
  EXPECT_EQ(r.starting_time_ns, m.starting_time_ns);
  EXPECT_EQ(r.message_count, 3u);
  ASSERT_EQ(r.topics_with_message_count.size(), 1u);
  EXPECT_EQ(r.topics_with_message_count[0].topic_metadata.name, "/event_camera/events");
  EXPECT_EQ(r.topics_with_message_count[0].topic_metadata.type, "event_camera_msgs/msg/EventPacket");
  EXPECT_EQ(r.topics_with_message_count[0].topic_metadata.offered_qos_profiles,
            m.topics_with_message_count[0].topic_metadata.offered_qos_profiles);
  EXPECT_EQ(r.topics_with_message_count[0].message_count, 3u);
  ASSERT_EQ(r.files.size(), 2u);
  EXPECT_EQ(r.files[1].path, "flight_1.mcap");
  EXPECT_EQ(r.files[1].starting_time_ns, m.starting_time_ns + 2'000'000'000);
  EXPECT_EQ(r.files[1].duration_ns, 500'000'000u);
  EXPECT_EQ(r.files[1].message_count, 1u);
  EXPECT_EQ(r.compression_format, "");
  // The layout rosbag2 expects: the top key and the version line.
  const std::string text = metadata_to_yaml(m);
  EXPECT_EQ(text.rfind("rosbag2_bagfile_information:\n  version: 5\n", 0), 0u) << text;
  EXPECT_FALSE(std::filesystem::exists(dir / "metadata.yaml.tmp"));
}

TEST(Rosbag2Metadata, GivenTheRealVersion4BagWhenReadThenItsFields)
{
  const BagMetadata m = read_metadata(kRealBag);
  EXPECT_EQ(m.version, 4);
  EXPECT_EQ(m.storage_identifier, "sqlite3");
  EXPECT_EQ(m.relative_file_paths, std::vector<std::string>{"test_data_mono_cd_0.db3"});
  EXPECT_EQ(m.duration_ns, 50000u);
  EXPECT_EQ(m.starting_time_ns, 1639872000000000000ull);
  EXPECT_EQ(m.message_count, 2u);
  ASSERT_EQ(m.topics_with_message_count.size(), 1u);
  EXPECT_EQ(m.topics_with_message_count[0].topic_metadata.type, "event_array_msgs/msg/EventArray");
  EXPECT_EQ(m.topics_with_message_count[0].topic_metadata.offered_qos_profiles, "");
  EXPECT_TRUE(m.files.empty());
}

TEST(Rosbag2Metadata, GivenAFolderWithoutMetadataWhenReadThenErrorNamesTheFile)
{
  TempDir dir("nometa");
  const std::string e = error_of([&] { read_metadata(dir.path()); });
  EXPECT_NE(e.find((dir / "metadata.yaml").string()), std::string::npos) << e;
  EXPECT_NE(e.find("missing"), std::string::npos) << e;
}

TEST(Rosbag2Metadata, GivenBadMetadataWhenParsedThenErrorsNameFileKeyAndValue)
{
  EXPECT_NE(error_of([] { metadata_from_yaml("a: [", "m.yaml"); }).find("m.yaml: not valid YAML"),
            std::string::npos);
  EXPECT_NE(error_of([] { metadata_from_yaml("other: 1", "m.yaml"); })
                .find("missing key rosbag2_bagfile_information"),
            std::string::npos);
  std::string text = metadata_to_yaml(sample_metadata());
  const std::string bad = std::regex_replace(text, std::regex("message_count: 3\n  topics"),
                                             "message_count: lots\n  topics");
  ASSERT_NE(bad, text);
  const std::string e = error_of([&] { metadata_from_yaml(bad, "m.yaml"); });
  EXPECT_NE(e.find("rosbag2_bagfile_information.message_count: bad value \"lots\""), std::string::npos) << e;
  const std::string no_name = std::regex_replace(text, std::regex("name: /event_camera/events"), "nom: x");
  const std::string e2 = error_of([&] { metadata_from_yaml(no_name, "m.yaml"); });
  EXPECT_NE(e2.find("topics_with_message_count[0].topic_metadata.name"), std::string::npos) << e2;
  const std::string v3 = std::regex_replace(text, std::regex("version: 5"), "version: 3");
  EXPECT_NE(error_of([&] { metadata_from_yaml(v3, "m.yaml"); }).find("version: 3 is not supported"),
            std::string::npos);
}

TEST(QosYaml, GivenProfilesWhenWrittenAndParsedThenTheSameProfiles)
{
  const std::vector<OfferedQos> q = {
      OfferedQos{History::KeepLast, 5, Reliability::BestEffort, Durability::Volatile},
      OfferedQos{History::KeepAll, 0, Reliability::Reliable, Durability::TransientLocal}};
  const std::string text = offered_qos_yaml(q);
  EXPECT_NE(text.find("reliability: 2"), std::string::npos) << text;
  EXPECT_NE(text.find("durability: 1"), std::string::npos) << text;
  EXPECT_EQ(parse_offered_qos_yaml(text, "t"), q);
  EXPECT_TRUE(parse_offered_qos_yaml("", "t").empty());
  EXPECT_EQ(offered_qos_yaml({}), "");
}

TEST(QosYaml, GivenABadValueWhenParsedThenErrorNamesIndexKeyAndValue)
{
  const std::string bad = "- history: 1\n  depth: 5\n  reliability: 9\n  durability: 2\n";
  const std::string e = error_of([&] { parse_offered_qos_yaml(bad, "ch /x"); });
  EXPECT_NE(e.find("ch /x: offered_qos_profiles[0].reliability: value 9"), std::string::npos) << e;
  const std::string e2 = error_of([&] { parse_offered_qos_yaml("- depth: 5\n", "ch /x"); });
  EXPECT_NE(e2.find("missing key \"history\""), std::string::npos) << e2;
}

}  // namespace
}  // namespace evrace::bag
