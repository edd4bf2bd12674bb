#pragma once
// Encoding and decoding of MCAP record bodies (little-endian; strings and byte arrays with a
// uint32 length, maps and arrays with a uint32 byte length). Internal to evrace_bag.

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "evrace/bag/mcap_types.hpp"

namespace evrace::bag {

inline constexpr uint64_t kRecordPrefix = 9;  // opcode + uint64 length
inline constexpr uint64_t kFooterRecordSize = kRecordPrefix + 8 + 8 + 4;

// Appends records to a byte buffer.
class RecordBuilder {
 public:
  explicit RecordBuilder(std::vector<uint8_t>& out) : out_(out) {}
  void u8(uint8_t v) { out_.push_back(v); }
  void u16(uint16_t v) { put(v, 2); }
  void u32(uint32_t v) { put(v, 4); }
  void u64(uint64_t v) { put(v, 8); }
  void str(const std::string& s);
  void bytes(std::span<const uint8_t> b) { out_.insert(out_.end(), b.begin(), b.end()); }
  size_t begin_record(Opcode op);     // returns where the record starts
  void end_record(size_t start);      // patches the length field
  size_t size() const { return out_.size(); }
  void patch_u32(size_t at, uint32_t v);

 private:
  void put(uint64_t v, int n);
  std::vector<uint8_t>& out_;
};

void append_header(RecordBuilder& b, const McapHeader& h);
void append_schema(RecordBuilder& b, const McapSchema& s);
void append_channel(RecordBuilder& b, const McapChannel& c);
void append_message(RecordBuilder& b, uint16_t channel_id, uint32_t sequence, uint64_t log_time,
                    uint64_t publish_time, std::span<const uint8_t> data);
void append_statistics(RecordBuilder& b, const McapStatistics& s);
void append_chunk_index(RecordBuilder& b, const McapChunkIndex& c);
void append_message_index(RecordBuilder& b, uint16_t channel_id,
                          const std::vector<std::pair<uint64_t, uint64_t>>& entries);

// Bounds-checked reading of one record body; errors name file, absolute offset and field.
class ByteReader {
 public:
  ByteReader(std::span<const uint8_t> body, const std::string& file, uint64_t body_offset,
             const char* record)
      : body_(body), file_(file), base_(body_offset), record_(record) {}
  uint8_t u8(const char* field) { return static_cast<uint8_t>(get(1, field)); }
  uint16_t u16(const char* field) { return static_cast<uint16_t>(get(2, field)); }
  uint32_t u32(const char* field) { return static_cast<uint32_t>(get(4, field)); }
  uint64_t u64(const char* field) { return get(8, field); }
  std::string str(const char* field);
  std::span<const uint8_t> bytes(uint64_t n, const char* field);
  std::span<const uint8_t> rest() { return body_.subspan(pos_); }
  size_t remaining() const { return body_.size() - pos_; }
  uint64_t offset() const { return base_ + pos_; }
  [[noreturn]] void fail(const std::string& what) const;

 private:
  uint64_t get(int n, const char* field);
  void need(uint64_t n, const char* field) const;
  std::span<const uint8_t> body_;
  const std::string& file_;
  uint64_t base_;
  const char* record_;
  size_t pos_ = 0;
};

McapHeader parse_header(ByteReader& r);
McapSchema parse_schema(ByteReader& r);
McapChannel parse_channel(ByteReader& r);
// Fills everything but data; returns the payload as a view into the body.
std::span<const uint8_t> parse_message(ByteReader& r, McapMessage& m);
McapStatistics parse_statistics(ByteReader& r);
McapChunkIndex parse_chunk_index(ByteReader& r);
McapFooter parse_footer(ByteReader& r);

struct ChunkRecord {
  uint64_t message_start_time_ns = 0;
  uint64_t message_end_time_ns = 0;
  uint64_t uncompressed_size = 0;
  uint32_t uncompressed_crc = 0;
  std::string compression;
  std::span<const uint8_t> records;  // compressed
  uint64_t records_offset = 0;       // file offset of the compressed bytes
};
ChunkRecord parse_chunk(ByteReader& r);

const char* opcode_name(uint8_t opcode);

}  // namespace evrace::bag
