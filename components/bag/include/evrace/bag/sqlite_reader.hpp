#pragma once
// Reads rosbag2's SQLite storage (.db3): tables topics(id, name, type, serialization_format,
// offered_qos_profiles) and messages(id, topic_id, timestamp [ns], data [CDR with header]).
// Read-only; never modifies the file.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

struct sqlite3;
struct sqlite3_stmt;

namespace evrace::bag {

struct Db3Topic {
  int64_t id = 0;
  std::string name;
  std::string type;
  std::string serialization_format;
  std::string offered_qos_profiles;  // "" in older bags
};

struct Db3Message {
  int64_t id = 0;  // row id
  int64_t topic_id = 0;
  int64_t timestamp_ns = 0;
  std::vector<uint8_t> data;
};

class Db3Reader {
 public:
  // Opens read-only and loads the topics. Throws BagError naming the file and SQLite's message
  // (not a database, missing table or column, ...).
  explicit Db3Reader(const std::filesystem::path& path);
  ~Db3Reader();
  Db3Reader(const Db3Reader&) = delete;
  Db3Reader& operator=(const Db3Reader&) = delete;

  const std::vector<Db3Topic>& topics() const { return topics_; }
  const Db3Topic* topic(int64_t id) const;  // nullptr when unknown
  uint64_t message_count();
  // Messages in timestamp order (ties: row id). Throws BagError on a corrupt page or a message
  // whose topic_id is not in topics (naming the row id).
  bool next(Db3Message& out);

 private:
  [[noreturn]] void fail(const std::string& what) const;
  std::string name_;
  sqlite3* db_ = nullptr;
  sqlite3_stmt* messages_ = nullptr;
  std::vector<Db3Topic> topics_;
};

}  // namespace evrace::bag
