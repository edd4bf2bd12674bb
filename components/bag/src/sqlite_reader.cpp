#include "evrace/bag/sqlite_reader.hpp"

#include <fmt/format.h>
#include <sqlite3.h>

#include "evrace/bag/bag_error.hpp"

namespace evrace::bag {

namespace {

std::string column_text(sqlite3_stmt* s, int col)
{
  const unsigned char* t = sqlite3_column_text(s, col);
  return t ? std::string(reinterpret_cast<const char*>(t)) : std::string();
}

}  // namespace

void Db3Reader::fail(const std::string& what) const
{
  throw BagError(fmt::format("{}: {}: {}", name_, what, db_ ? sqlite3_errmsg(db_) : "no database"));
}

Db3Reader::Db3Reader(const std::filesystem::path& path) : name_(path.string())
{
  if (!std::filesystem::is_regular_file(path)) {
    throw BagError(fmt::format("{}: no such .db3 file", name_));
  }
  if (sqlite3_open_v2(name_.c_str(), &db_, SQLITE_OPEN_READONLY, nullptr) != SQLITE_OK) {
    const std::string msg = db_ ? sqlite3_errmsg(db_) : "out of memory";
    sqlite3_close(db_);
    db_ = nullptr;
    throw BagError(fmt::format("{}: cannot open as SQLite: {}", name_, msg));
  }
  try {
    sqlite3_stmt* s = nullptr;
    const char* topics_sql =
        "SELECT id, name, type, serialization_format, offered_qos_profiles FROM topics ORDER BY id";
    if (sqlite3_prepare_v2(db_, topics_sql, -1, &s, nullptr) != SQLITE_OK) {
      // Older bags (Foxy) have no offered_qos_profiles column.
      sqlite3_finalize(s);
      s = nullptr;
      topics_sql = "SELECT id, name, type, serialization_format, '' FROM topics ORDER BY id";
      if (sqlite3_prepare_v2(db_, topics_sql, -1, &s, nullptr) != SQLITE_OK) {
        fail("not a rosbag2 database (reading table topics)");
      }
    }
    int rc = 0;
    while ((rc = sqlite3_step(s)) == SQLITE_ROW) {
      Db3Topic t;
      t.id = sqlite3_column_int64(s, 0);
      t.name = column_text(s, 1);
      t.type = column_text(s, 2);
      t.serialization_format = column_text(s, 3);
      t.offered_qos_profiles = column_text(s, 4);
      topics_.push_back(std::move(t));
    }
    sqlite3_finalize(s);
    if (rc != SQLITE_DONE) {
      fail("reading table topics");
    }
    const char* messages_sql =
        "SELECT id, topic_id, timestamp, data FROM messages ORDER BY timestamp, id";
    if (sqlite3_prepare_v2(db_, messages_sql, -1, &messages_, nullptr) != SQLITE_OK) {
      fail("not a rosbag2 database (reading table messages)");
    }
  } catch (...) {
    sqlite3_finalize(messages_);
    sqlite3_close(db_);
    throw;
  }
}

Db3Reader::~Db3Reader()
{
  sqlite3_finalize(messages_);
  sqlite3_close(db_);
}

const Db3Topic* Db3Reader::topic(int64_t id) const
{
  for (const Db3Topic& t : topics_) {
    if (t.id == id) {
      return &t;
    }
  }
  return nullptr;
}

uint64_t Db3Reader::message_count()
{
  sqlite3_stmt* s = nullptr;
  if (sqlite3_prepare_v2(db_, "SELECT COUNT(*) FROM messages", -1, &s, nullptr) != SQLITE_OK) {
    fail("counting messages");
  }
  const int rc = sqlite3_step(s);
  const int64_t n = rc == SQLITE_ROW ? sqlite3_column_int64(s, 0) : -1;
  sqlite3_finalize(s);
  if (n < 0) {
    fail("counting messages");
  }
  return static_cast<uint64_t>(n);
}

bool Db3Reader::next(Db3Message& out)
{
  const int rc = sqlite3_step(messages_);
  if (rc == SQLITE_DONE) {
    return false;
  }
  if (rc != SQLITE_ROW) {
    fail(fmt::format("reading table messages after row id {}", out.id));
  }
  out.id = sqlite3_column_int64(messages_, 0);
  out.topic_id = sqlite3_column_int64(messages_, 1);
  out.timestamp_ns = sqlite3_column_int64(messages_, 2);
  if (topic(out.topic_id) == nullptr) {
    throw BagError(fmt::format("{}: messages row id {}: topic_id {} is not in table topics", name_,
                               out.id, out.topic_id));
  }
  const auto* blob = static_cast<const uint8_t*>(sqlite3_column_blob(messages_, 3));
  const int n = sqlite3_column_bytes(messages_, 3);
  out.data.assign(blob, blob + n);
  return true;
}

}  // namespace evrace::bag
