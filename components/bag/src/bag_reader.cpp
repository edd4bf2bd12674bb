#include "evrace/bag/bag_reader.hpp"

#include <fmt/format.h>

#include <map>
#include <optional>

#include "evrace/bag/bag_error.hpp"
#include "evrace/bag/mcap_reader.hpp"
#include "evrace/bag/rosbag2_metadata.hpp"
#include "evrace/bag/sqlite_reader.hpp"

namespace evrace::bag {
namespace {

// The topics of one file, merged into the bag's list by name.
class TopicTable {
 public:
  const BagTopic* add(const BagTopic& t)
  {
    for (const auto& have : topics_) {
      if (have->name == t.name) {
        return have.get();
      }
    }
    topics_.push_back(std::make_unique<BagTopic>(t));
    return topics_.back().get();
  }
  std::vector<BagTopic> all() const
  {
    std::vector<BagTopic> out;
    for (const auto& t : topics_) out.push_back(*t);
    return out;
  }

 private:
  std::vector<std::unique_ptr<BagTopic>> topics_;  // stable addresses for BagMessage::topic
};

class McapFileSource {
 public:
  McapFileSource(const std::filesystem::path& path, TopicTable& table)
  {
    try {
      indexed_ = std::make_unique<McapIndexedReader>(path);
    } catch (const BagError&) {
      stream_ = std::make_unique<McapStreamReader>(path);  // no summary: read what is there
    }
    if (indexed_) {
      const McapSummary& s = indexed_->summary();
      for (const auto& [id, c] : s.channels) {
        map_channel(c, s.schemas, table, s.statistics.channel_message_counts);
      }
      cursor_.emplace(indexed_->messages());
    }
  }

  bool next(BagMessage& out, TopicTable& table)
  {
    McapMessage m;
    if (cursor_) {
      if (!cursor_->next(m)) return false;
    } else {
      if (!stream_->next(m)) return false;
      if (topic_by_channel_.count(m.channel_id) == 0) {
        map_channel(stream_->channels().at(m.channel_id), stream_->schemas(), table, {});
      }
    }
    out.topic = topic_by_channel_.at(m.channel_id);
    out.log_time_ns = m.log_time_ns;
    out.data = std::move(m.data);
    return true;
  }

 private:
  void map_channel(const McapChannel& c, const std::map<uint16_t, McapSchema>& schemas,
                   TopicTable& table, const std::map<uint16_t, uint64_t>& counts)
  {
    BagTopic t;
    t.name = c.topic;
    auto s = schemas.find(c.schema_id);
    t.type = s == schemas.end() ? "" : s->second.name;
    t.serialization_format = c.message_encoding;
    auto q = c.metadata.find("offered_qos_profiles");
    t.offered_qos_profiles = q == c.metadata.end() ? "" : q->second;
    auto n = counts.find(c.id);
    t.message_count = n == counts.end() ? 0 : n->second;
    topic_by_channel_[c.id] = table.add(t);
  }

  std::unique_ptr<McapIndexedReader> indexed_;
  std::optional<McapMessageCursor> cursor_;
  std::unique_ptr<McapStreamReader> stream_;
  std::map<uint16_t, const BagTopic*> topic_by_channel_;
};

class Db3FileSource {
 public:
  Db3FileSource(const std::filesystem::path& path, TopicTable& table) : db_(path)
  {
    for (const Db3Topic& t : db_.topics()) {
      topic_by_id_[t.id] = table.add(BagTopic{t.name, t.type, t.serialization_format,
                                              t.offered_qos_profiles, 0});
    }
  }
  bool next(BagMessage& out)
  {
    Db3Message m;
    if (!db_.next(m)) return false;
    out.topic = topic_by_id_.at(m.topic_id);
    out.log_time_ns = static_cast<uint64_t>(m.timestamp_ns);
    out.data = std::move(m.data);
    return true;
  }

 private:
  Db3Reader db_;
  std::map<int64_t, const BagTopic*> topic_by_id_;
};

// Reads files one after the other. The topic table is filled from every file up front (the
// metadata's counts win), so topics() is complete before the first message.
class FilesBagReader : public BagReader {
 public:
  FilesBagReader(std::vector<std::filesystem::path> files, bool sqlite,
                 const std::vector<TopicInfo>& metadata_topics)
      : files_(std::move(files)), sqlite_(sqlite)
  {
    for (const TopicInfo& t : metadata_topics) {
      table_.add(BagTopic{t.topic_metadata.name, t.topic_metadata.type,
                          t.topic_metadata.serialization_format,
                          t.topic_metadata.offered_qos_profiles, t.message_count});
    }
    open(0);
  }
  std::vector<BagTopic> topics() const override { return table_.all(); }
  bool next(BagMessage& out) override
  {
    while (current_ < files_.size()) {
      const bool got = mcap_ ? mcap_->next(out, table_) : db3_->next(out);
      if (got) return true;
      open(current_ + 1);
    }
    return false;
  }

 private:
  void open(size_t index)
  {
    current_ = index;
    mcap_.reset();
    db3_.reset();
    if (index >= files_.size()) return;
    if (sqlite_) {
      db3_ = std::make_unique<Db3FileSource>(files_[index], table_);
    } else {
      mcap_ = std::make_unique<McapFileSource>(files_[index], table_);
    }
  }
  std::vector<std::filesystem::path> files_;
  bool sqlite_;
  TopicTable table_;
  size_t current_ = 0;
  std::unique_ptr<McapFileSource> mcap_;
  std::unique_ptr<Db3FileSource> db3_;
};

}  // namespace

std::unique_ptr<BagReader> open_bag(const std::filesystem::path& path)
{
  if (std::filesystem::is_directory(path)) {
    const BagMetadata m = read_metadata(path);
    const std::string where = (path / kMetadataFileName).string();
    bool sqlite = false;
    if (m.storage_identifier == "sqlite3") {
      sqlite = true;
    } else if (m.storage_identifier != "mcap") {
      throw BagError(fmt::format("{}: storage_identifier \"{}\" is not supported (mcap, sqlite3)", where,
                                 m.storage_identifier));
    }
    if (!m.compression_format.empty()) {
      throw BagError(fmt::format("{}: compression_format \"{}\" (whole-file compression) is not "
                                 "supported; MCAP chunk compression is",
                                 where, m.compression_format));
    }
    if (m.relative_file_paths.empty()) {
      throw BagError(fmt::format("{}: relative_file_paths is empty", where));
    }
    std::vector<std::filesystem::path> files;
    for (const std::string& f : m.relative_file_paths) {
      std::filesystem::path p = path / f;
      if (!std::filesystem::is_regular_file(p)) {
        // Some rosbag2 versions list paths relative to the bag's parent folder.
        const std::filesystem::path alt = path.parent_path() / f;
        if (!std::filesystem::is_regular_file(alt)) {
          throw BagError(fmt::format("{}: relative_file_paths entry \"{}\": no such file {}", where, f,
                                     p.string()));
        }
        p = alt;
      }
      files.push_back(p);
    }
    return std::make_unique<FilesBagReader>(files, sqlite, m.topics_with_message_count);
  }
  const std::string ext = path.extension().string();
  if (ext == ".db3") {
    return std::make_unique<FilesBagReader>(std::vector<std::filesystem::path>{path}, true,
                                            std::vector<TopicInfo>{});
  }
  if (ext == ".mcap") {
    return std::make_unique<FilesBagReader>(std::vector<std::filesystem::path>{path}, false,
                                            std::vector<TopicInfo>{});
  }
  throw BagError(fmt::format("{}: not a bag (a rosbag2 folder, a .mcap or a .db3 file)", path.string()));
}

}  // namespace evrace::bag
