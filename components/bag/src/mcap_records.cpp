#include "mcap_records.hpp"

#include <fmt/format.h>

#include "evrace/bag/bag_error.hpp"

namespace evrace::bag {

void RecordBuilder::put(uint64_t v, int n)
{
  for (int i = 0; i < n; ++i) {
    out_.push_back(static_cast<uint8_t>(v >> (8 * i)));
  }
}

void RecordBuilder::str(const std::string& s)
{
  u32(static_cast<uint32_t>(s.size()));
  out_.insert(out_.end(), s.begin(), s.end());
}

size_t RecordBuilder::begin_record(Opcode op)
{
  const size_t start = out_.size();
  u8(static_cast<uint8_t>(op));
  u64(0);
  return start;
}

void RecordBuilder::end_record(size_t start)
{
  const uint64_t len = out_.size() - start - kRecordPrefix;
  for (int i = 0; i < 8; ++i) {
    out_[start + 1 + static_cast<size_t>(i)] = static_cast<uint8_t>(len >> (8 * i));
  }
}

void RecordBuilder::patch_u32(size_t at, uint32_t v)
{
  for (int i = 0; i < 4; ++i) {
    out_[at + static_cast<size_t>(i)] = static_cast<uint8_t>(v >> (8 * i));
  }
}

void append_header(RecordBuilder& b, const McapHeader& h)
{
  const size_t r = b.begin_record(Opcode::Header);
  b.str(h.profile);
  b.str(h.library);
  b.end_record(r);
}

void append_schema(RecordBuilder& b, const McapSchema& s)
{
  const size_t r = b.begin_record(Opcode::Schema);
  b.u16(s.id);
  b.str(s.name);
  b.str(s.encoding);
  b.str(s.data);
  b.end_record(r);
}

void append_channel(RecordBuilder& b, const McapChannel& c)
{
  const size_t r = b.begin_record(Opcode::Channel);
  b.u16(c.id);
  b.u16(c.schema_id);
  b.str(c.topic);
  b.str(c.message_encoding);
  const size_t map_len = b.size();
  b.u32(0);
  for (const auto& [k, v] : c.metadata) {
    b.str(k);
    b.str(v);
  }
  b.patch_u32(map_len, static_cast<uint32_t>(b.size() - map_len - 4));
  b.end_record(r);
}

void append_message(RecordBuilder& b, uint16_t channel_id, uint32_t sequence, uint64_t log_time,
                    uint64_t publish_time, std::span<const uint8_t> data)
{
  b.u8(static_cast<uint8_t>(Opcode::Message));
  b.u64(2 + 4 + 8 + 8 + data.size());
  b.u16(channel_id);
  b.u32(sequence);
  b.u64(log_time);
  b.u64(publish_time);
  b.bytes(data);
}

void append_statistics(RecordBuilder& b, const McapStatistics& s)
{
  const size_t r = b.begin_record(Opcode::Statistics);
  b.u64(s.message_count);
  b.u16(s.schema_count);
  b.u32(s.channel_count);
  b.u32(s.attachment_count);
  b.u32(s.metadata_count);
  b.u32(s.chunk_count);
  b.u64(s.message_start_time_ns);
  b.u64(s.message_end_time_ns);
  b.u32(static_cast<uint32_t>(s.channel_message_counts.size() * 10));
  for (const auto& [id, n] : s.channel_message_counts) {
    b.u16(id);
    b.u64(n);
  }
  b.end_record(r);
}

void append_chunk_index(RecordBuilder& b, const McapChunkIndex& c)
{
  const size_t r = b.begin_record(Opcode::ChunkIndex);
  b.u64(c.message_start_time_ns);
  b.u64(c.message_end_time_ns);
  b.u64(c.chunk_start_offset);
  b.u64(c.chunk_length);
  b.u32(static_cast<uint32_t>(c.message_index_offsets.size() * 10));
  for (const auto& [id, off] : c.message_index_offsets) {
    b.u16(id);
    b.u64(off);
  }
  b.u64(c.message_index_length);
  b.str(c.compression);
  b.u64(c.compressed_size);
  b.u64(c.uncompressed_size);
  b.end_record(r);
}

void append_message_index(RecordBuilder& b, uint16_t channel_id,
                          const std::vector<std::pair<uint64_t, uint64_t>>& entries)
{
  const size_t r = b.begin_record(Opcode::MessageIndex);
  b.u16(channel_id);
  b.u32(static_cast<uint32_t>(entries.size() * 16));
  for (const auto& [t, off] : entries) {
    b.u64(t);
    b.u64(off);
  }
  b.end_record(r);
}

void ByteReader::fail(const std::string& what) const
{
  throw BagError(fmt::format("{}: offset {}: {} record: {}", file_, offset(), record_, what));
}

void ByteReader::need(uint64_t n, const char* field) const
{
  if (n > remaining()) {
    fail(fmt::format("field {} needs {} bytes, only {} left in the record", field, n, remaining()));
  }
}

uint64_t ByteReader::get(int n, const char* field)
{
  need(static_cast<uint64_t>(n), field);
  uint64_t v = 0;
  for (int i = 0; i < n; ++i) {
    v |= uint64_t{body_[pos_ + static_cast<size_t>(i)]} << (8 * i);
  }
  pos_ += static_cast<size_t>(n);
  return v;
}

std::string ByteReader::str(const char* field)
{
  const uint32_t n = u32(field);
  const auto b = bytes(n, field);
  return std::string(b.begin(), b.end());
}

std::span<const uint8_t> ByteReader::bytes(uint64_t n, const char* field)
{
  need(n, field);
  const auto b = body_.subspan(pos_, static_cast<size_t>(n));
  pos_ += static_cast<size_t>(n);
  return b;
}

McapHeader parse_header(ByteReader& r)
{
  McapHeader h;
  h.profile = r.str("profile");
  h.library = r.str("library");
  return h;
}

McapSchema parse_schema(ByteReader& r)
{
  McapSchema s;
  s.id = r.u16("id");
  s.name = r.str("name");
  s.encoding = r.str("encoding");
  s.data = r.str("data");
  return s;
}

McapChannel parse_channel(ByteReader& r)
{
  McapChannel c;
  c.id = r.u16("id");
  c.schema_id = r.u16("schema_id");
  c.topic = r.str("topic");
  c.message_encoding = r.str("message_encoding");
  const uint32_t map_len = r.u32("metadata length");
  if (map_len > r.remaining()) {
    r.fail(fmt::format("metadata length {} exceeds the {} bytes left", map_len, r.remaining()));
  }
  const size_t end_left = r.remaining() - map_len;
  while (r.remaining() > end_left) {
    std::string key = r.str("metadata key");
    c.metadata[key] = r.str("metadata value");
  }
  if (r.remaining() != end_left) {
    r.fail(fmt::format("metadata overruns its declared length {}", map_len));
  }
  return c;
}

std::span<const uint8_t> parse_message(ByteReader& r, McapMessage& m)
{
  m.channel_id = r.u16("channel_id");
  m.sequence = r.u32("sequence");
  m.log_time_ns = r.u64("log_time");
  m.publish_time_ns = r.u64("publish_time");
  return r.rest();
}

namespace {

// A map<uint16, uint64> with a uint32 byte length.
std::map<uint16_t, uint64_t> parse_u16_u64_map(ByteReader& r, const char* field)
{
  const uint32_t len = r.u32(field);
  if (len % 10 != 0 || len > r.remaining()) {
    r.fail(fmt::format("{} byte length {} is not a multiple of 10 within the {} bytes left", field,
                       len, r.remaining()));
  }
  std::map<uint16_t, uint64_t> m;
  for (uint32_t i = 0; i < len / 10; ++i) {
    const uint16_t k = r.u16(field);
    m[k] = r.u64(field);
  }
  return m;
}

}  // namespace

McapStatistics parse_statistics(ByteReader& r)
{
  McapStatistics s;
  s.message_count = r.u64("message_count");
  s.schema_count = r.u16("schema_count");
  s.channel_count = r.u32("channel_count");
  s.attachment_count = r.u32("attachment_count");
  s.metadata_count = r.u32("metadata_count");
  s.chunk_count = r.u32("chunk_count");
  s.message_start_time_ns = r.u64("message_start_time");
  s.message_end_time_ns = r.u64("message_end_time");
  s.channel_message_counts = parse_u16_u64_map(r, "channel_message_counts");
  return s;
}

McapChunkIndex parse_chunk_index(ByteReader& r)
{
  McapChunkIndex c;
  c.message_start_time_ns = r.u64("message_start_time");
  c.message_end_time_ns = r.u64("message_end_time");
  c.chunk_start_offset = r.u64("chunk_start_offset");
  c.chunk_length = r.u64("chunk_length");
  c.message_index_offsets = parse_u16_u64_map(r, "message_index_offsets");
  c.message_index_length = r.u64("message_index_length");
  c.compression = r.str("compression");
  c.compressed_size = r.u64("compressed_size");
  c.uncompressed_size = r.u64("uncompressed_size");
  return c;
}

McapFooter parse_footer(ByteReader& r)
{
  McapFooter f;
  f.summary_start = r.u64("summary_start");
  f.summary_offset_start = r.u64("summary_offset_start");
  f.summary_crc = r.u32("summary_crc");
  return f;
}

ChunkRecord parse_chunk(ByteReader& r)
{
  ChunkRecord c;
  c.message_start_time_ns = r.u64("message_start_time");
  c.message_end_time_ns = r.u64("message_end_time");
  c.uncompressed_size = r.u64("uncompressed_size");
  c.uncompressed_crc = r.u32("uncompressed_crc");
  c.compression = r.str("compression");
  const uint64_t n = r.u64("records length");
  c.records_offset = r.offset();
  c.records = r.bytes(n, "records");
  return c;
}

const char* opcode_name(uint8_t opcode)
{
  switch (static_cast<Opcode>(opcode)) {
    case Opcode::Header: return "Header";
    case Opcode::Footer: return "Footer";
    case Opcode::Schema: return "Schema";
    case Opcode::Channel: return "Channel";
    case Opcode::Message: return "Message";
    case Opcode::Chunk: return "Chunk";
    case Opcode::MessageIndex: return "MessageIndex";
    case Opcode::ChunkIndex: return "ChunkIndex";
    case Opcode::Attachment: return "Attachment";
    case Opcode::AttachmentIndex: return "AttachmentIndex";
    case Opcode::Statistics: return "Statistics";
    case Opcode::Metadata: return "Metadata";
    case Opcode::MetadataIndex: return "MetadataIndex";
    case Opcode::SummaryOffset: return "SummaryOffset";
    case Opcode::DataEnd: return "DataEnd";
  }
  return "unknown";
}

}  // namespace evrace::bag
