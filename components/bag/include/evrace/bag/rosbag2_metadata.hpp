#pragma once
// metadata.yaml of a rosbag2 folder (key rosbag2_bagfile_information). Writes version 5 (readable
// by Humble and later); reads versions 4 to 5 (version 4 has no per-file list), and newer
// versions' extra keys are ignored.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace evrace::bag {

struct TopicMetadata {
  std::string name;                  // "/event_camera/events"
  std::string type;                  // "event_camera_msgs/msg/EventPacket"
  std::string serialization_format;  // "cdr"
  std::string offered_qos_profiles;  // YAML text (qos_yaml.hpp), may be ""
};

struct TopicInfo {
  TopicMetadata topic_metadata;
  uint64_t message_count = 0;
};

struct FileInfo {  // version 5 "files" entries
  std::string path;  // relative to the bag folder
  uint64_t starting_time_ns = 0;
  uint64_t duration_ns = 0;
  uint64_t message_count = 0;
};

struct BagMetadata {
  int version = 5;
  std::string storage_identifier;  // "mcap" or "sqlite3"
  std::vector<std::string> relative_file_paths;
  uint64_t duration_ns = 0;
  uint64_t starting_time_ns = 0;  // nanoseconds since the epoch
  uint64_t message_count = 0;
  std::vector<TopicInfo> topics_with_message_count;
  std::string compression_format;  // "" (evrace compresses MCAP chunks instead)
  std::string compression_mode;    // ""
  std::vector<FileInfo> files;
};

inline constexpr const char* kMetadataFileName = "metadata.yaml";

// "<folder>/<bag name>_<index>.<extension>" relative names: "flight_0.mcap", "flight_1.mcap".
std::string split_file_name(const std::string& bag_name, int index, const std::string& extension);

std::string metadata_to_yaml(const BagMetadata& metadata);
// where: the file name, for errors.
BagMetadata metadata_from_yaml(const std::string& yaml, const std::string& where);

// <folder>/metadata.yaml; writing goes through a temporary file and a rename (never half-written).
void write_metadata(const std::filesystem::path& folder, const BagMetadata& metadata);
// Throws BagError naming the file (missing file, bad YAML, missing key, bad value).
BagMetadata read_metadata(const std::filesystem::path& folder);

}  // namespace evrace::bag
