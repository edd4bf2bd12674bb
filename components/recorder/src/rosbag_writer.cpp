#include "evrace/recorder/rosbag_writer.hpp"

#include <fmt/core.h>

#include <system_error>

#include "evrace/bag/bag_error.hpp"
#include "evrace/bag/mcap_metadata.hpp"
#include "evrace/bag/qos_yaml.hpp"
#include "evrace/msgs/schemas.hpp"

namespace evrace::recorder {

namespace fs = std::filesystem;

bag::Compression parse_compression(const std::string& name) {
  if (name == "zstd") return bag::Compression::Zstd;
  if (name == "lz4") return bag::Compression::Lz4;
  if (name == "none" || name.empty()) return bag::Compression::None;
  throw bag::BagError(fmt::format("unknown compression '{}' (zstd, lz4, none)", name));
}

RosbagWriter::RosbagWriter(RosbagWriterOptions options) : options_(std::move(options)) {
  std::error_code ec;
  if (fs::exists(options_.folder, ec) && !fs::is_empty(options_.folder, ec)) {
    throw bag::BagError(fmt::format("{}: the bag folder exists and is not empty (choose another -o)",
                                    options_.folder.string()));
  }
  fs::create_directories(options_.folder, ec);
  if (ec) {
    throw bag::BagError(fmt::format("{}: cannot create the bag folder: {}", options_.folder.string(),
                                    ec.message()));
  }
  bag_name_ = fs::absolute(options_.folder).lexically_normal().filename().string();
  if (bag_name_.empty()) bag_name_ = fs::absolute(options_.folder).parent_path().filename().string();
  open_next_file();
}

RosbagWriter::~RosbagWriter() {
  try {
    close();
  } catch (...) {  // destructors never throw; close() explicitly to see errors
  }
}

void RosbagWriter::open_next_file() {
  if (file_) {
    file_->close();
    closed_bytes_ += file_->bytes_written();
  }
  const std::string name = bag::split_file_name(bag_name_, static_cast<int>(files_.size()), "mcap");
  bag::McapWriterOptions mo;
  mo.compression = options_.compression;
  mo.chunk_size_bytes = options_.chunk_size_bytes;
  mo.sync_chunks = options_.sync_chunks;
  mo.library = "evrace_recorder 0.1";
  file_ = std::make_unique<bag::McapWriter>(options_.folder / name, mo);
  files_.push_back(name);
  file_messages_ = 0;
  for (Topic& t : topics_) add_to_file(t);
  write_partial_metadata();
}

void RosbagWriter::add_to_file(Topic& topic) {
  uint16_t schema = 0;
  if (topic.known_type) {
    schema = file_->add_ros2_schema(topic.metadata.type);
  } else {
    schema = file_->add_schema(topic.metadata.type, "ros2msg", "");
  }
  topic.channel = file_->add_channel(schema, topic.metadata.name, "cdr",
                                     {{"offered_qos_profiles", topic.metadata.offered_qos_profiles}});
}

int RosbagWriter::add_topic(const std::string& name, const std::string& type,
                            const std::string& offered_qos_yaml) {
  if (failed_ || closed_) throw bag::BagError(fmt::format("{}: bag is closed", options_.folder.string()));
  Topic t;
  t.metadata = {name, type, "cdr", offered_qos_yaml};
  t.known_type = msgs::ros2msg_text(type).has_value();
  add_to_file(t);
  topics_.push_back(std::move(t));
  write_partial_metadata();
  return static_cast<int>(topics_.size() - 1);
}

void RosbagWriter::write(int topic, uint64_t log_time_ns, uint64_t publish_time_ns,
                         std::span<const uint8_t> cdr) {
  if (failed_ || closed_) throw bag::BagError(fmt::format("{}: bag is closed", options_.folder.string()));
  const uint16_t channel = topics_.at(static_cast<size_t>(topic)).channel;
  try {
    if (file_messages_ > 0) {
      const bool too_big = options_.max_file_bytes > 0 && file_->bytes_written() >= options_.max_file_bytes;
      const bool too_long = options_.max_file_duration_ns > 0 &&
                            log_time_ns >= file_first_log_ns_ + options_.max_file_duration_ns;
      if (too_big || too_long) open_next_file();
    }
    if (file_messages_ == 0) file_first_log_ns_ = log_time_ns;
    file_->write(channel, log_time_ns, publish_time_ns, cdr);
  } catch (...) {
    failed_ = true;
    throw;
  }
  ++file_messages_;
  ++messages_;
}

uint64_t RosbagWriter::bytes_on_disk() const {
  return closed_bytes_ + (file_ ? file_->bytes_written() : 0);
}

void RosbagWriter::write_partial_metadata() {
  bag::BagMetadata m;
  std::vector<std::string> closed(files_.begin(), files_.end() - 1);
  if (!closed.empty()) m = bag::metadata_from_mcap_files(options_.folder, closed);
  m.version = 5;
  m.storage_identifier = "mcap";
  m.relative_file_paths.push_back(files_.back());
  m.files.push_back(bag::FileInfo{files_.back(), 0, 0, 0});
  for (const Topic& t : topics_) {
    bool listed = false;
    for (const bag::TopicInfo& info : m.topics_with_message_count) {
      listed = listed || info.topic_metadata.name == t.metadata.name;
    }
    if (!listed) m.topics_with_message_count.push_back({t.metadata, 0});
  }
  bag::write_metadata(options_.folder, m);
}

void RosbagWriter::close() {
  if (closed_) return;
  closed_ = true;
  if (failed_) {
    // The open file has no summary: list it as it is; `evrace bag recover` indexes it.
    write_partial_metadata();
    return;
  }
  file_->close();
  bag::BagMetadata m = bag::metadata_from_mcap_files(options_.folder, files_);
  // Topics that never got a message are still part of the recording.
  for (const Topic& t : topics_) {
    bool listed = false;
    for (const bag::TopicInfo& info : m.topics_with_message_count) {
      listed = listed || info.topic_metadata.name == t.metadata.name;
    }
    if (!listed) m.topics_with_message_count.push_back({t.metadata, 0});
  }
  bag::write_metadata(options_.folder, m);
}

}  // namespace evrace::recorder
