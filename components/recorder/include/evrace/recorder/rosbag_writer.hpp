#pragma once
// A rosbag2 folder being written: <folder>/<name>_0.mcap, _1, ... (split by size or duration)
// plus metadata.yaml (version 5). Plain library, no DDS: the Recorder feeds it, tests drive it
// directly.
//
// metadata.yaml is written when the folder is created and at every split (partial: the open file
// is listed with no counts), and from the files' summaries at close(). After a crash the partial
// file and `evrace bag recover` restore the rest.

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "evrace/bag/mcap_types.hpp"
#include "evrace/bag/mcap_writer.hpp"
#include "evrace/bag/rosbag2_metadata.hpp"

namespace evrace::recorder {

struct RosbagWriterOptions {
  std::filesystem::path folder;  // created; must not exist or be empty
  bag::Compression compression = bag::Compression::Zstd;
  uint64_t chunk_size_bytes = 4 * 1024 * 1024;
  bool sync_chunks = true;
  uint64_t max_file_bytes = 0;     // 0: never split by size
  uint64_t max_file_duration_ns = 0;  // 0: never split by duration (log time)
};

class RosbagWriter {
 public:
  // Creates the folder and the first file and writes the partial metadata.yaml. Throws
  // bag::BagError naming the folder (exists and is not empty, cannot be created, ...).
  explicit RosbagWriter(RosbagWriterOptions options);
  ~RosbagWriter();  // close() unless done; never throws
  RosbagWriter(const RosbagWriter&) = delete;
  RosbagWriter& operator=(const RosbagWriter&) = delete;

  // A topic; returns its index for write(). The schema is the type's ros2msg text when evrace
  // knows the type, else an empty ros2msg schema (the bytes are still recorded).
  int add_topic(const std::string& name, const std::string& type, const std::string& offered_qos_yaml);
  // Throws bag::BagError on a failed write (disk full: the file keeps everything before the
  // failed chunk); the writer is then unusable and close() writes the partial metadata only.
  void write(int topic, uint64_t log_time_ns, uint64_t publish_time_ns, std::span<const uint8_t> cdr);
  // Finishes the last file and writes the final metadata.yaml. Idempotent. Throws bag::BagError.
  void close();

  bool known_type(int topic) const { return topics_.at(static_cast<size_t>(topic)).known_type; }
  uint64_t messages() const { return messages_; }
  uint64_t bytes_on_disk() const;
  size_t file_count() const { return files_.size(); }
  const std::vector<std::string>& files() const { return files_; }
  const std::filesystem::path& folder() const { return options_.folder; }

 private:
  struct Topic {
    bag::TopicMetadata metadata;
    bool known_type = true;
    uint16_t channel = 0;
  };
  void open_next_file();
  void add_to_file(Topic& topic);
  void write_partial_metadata();

  RosbagWriterOptions options_;
  std::string bag_name_;
  std::vector<Topic> topics_;
  std::vector<std::string> files_;  // relative names, the last one is open
  std::unique_ptr<bag::McapWriter> file_;
  uint64_t file_first_log_ns_ = 0;
  uint64_t file_messages_ = 0;
  uint64_t closed_bytes_ = 0;
  uint64_t messages_ = 0;
  bool failed_ = false;
  bool closed_ = false;
};

bag::Compression parse_compression(const std::string& name);  // "zstd", "lz4", "none"

}  // namespace evrace::recorder
