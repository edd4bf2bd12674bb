#include <fmt/format.h>

#include <algorithm>

#include "crc32.hpp"
#include "evrace/bag/bag_error.hpp"
#include "evrace/bag/mcap_reader.hpp"
#include "input_file.hpp"
#include "mcap_chunk.hpp"
#include "mcap_records.hpp"

namespace evrace::bag {

McapIndexedReader::McapIndexedReader(const std::filesystem::path& path)
    : file_(std::make_unique<InputFile>(path))
{
  const std::string& name = file_->name();
  const uint64_t size = file_->size();
  const uint64_t min_size = 2 * kMcapMagic.size() + kFooterRecordSize;
  std::vector<uint8_t> buf;
  file_->read_at(0, std::min<uint64_t>(size, kMcapMagic.size()), buf);
  if (size < kMcapMagic.size() || !std::equal(kMcapMagic.begin(), kMcapMagic.end(), buf.begin())) {
    throw BagError(fmt::format("{}: offset 0: not an MCAP file (bad or missing magic)", name));
  }
  const std::string no_summary = fmt::format(
      "{}: no valid Footer at the end (truncated or still being written?): run `evrace bag recover` "
      "or read it with McapStreamReader",
      name);
  if (size < min_size) {
    throw BagError(no_summary);
  }
  const uint64_t footer_offset = size - kMcapMagic.size() - kFooterRecordSize;
  file_->read_at(footer_offset, kFooterRecordSize + kMcapMagic.size(), buf);
  if (!std::equal(kMcapMagic.begin(), kMcapMagic.end(), buf.begin() + kFooterRecordSize) ||
      buf[0] != static_cast<uint8_t>(Opcode::Footer) || load_u64(buf.data() + 1) != 20) {
    throw BagError(no_summary);
  }
  McapFooter footer;
  {
    ByteReader r(std::span<const uint8_t>(buf).subspan(kRecordPrefix, 20), name,
                 footer_offset + kRecordPrefix, "Footer");
    footer = parse_footer(r);
  }
  const std::vector<uint8_t> footer_prefix(buf.begin(), buf.begin() + kRecordPrefix + 16);
  if (footer.summary_start == 0) {
    throw BagError(fmt::format("{}: offset {}: the Footer says the file has no summary (summary_start "
                               "0): read it with McapStreamReader",
                               name, footer_offset));
  }
  if (footer.summary_start < kMcapMagic.size() || footer.summary_start > footer_offset) {
    throw BagError(fmt::format("{}: offset {}: Footer summary_start {} is outside the file's data "
                               "(footer at {})",
                               name, footer_offset, footer.summary_start, footer_offset));
  }
  std::vector<uint8_t> summary;
  file_->read_at(footer.summary_start, footer_offset - footer.summary_start, summary);
  if (footer.summary_crc != 0) {
    Crc32 c;
    c.update(summary);
    c.update(footer_prefix);
    if (c.value() != footer.summary_crc) {
      throw BagError(fmt::format("{}: offset {}: summary CRC mismatch: stored 0x{:08x}, computed 0x{:08x}",
                                 name, footer_offset, footer.summary_crc, c.value()));
    }
  }

  // Header: the first record after the magic.
  file_->read_at(kMcapMagic.size(), kRecordPrefix, buf);
  if (buf[0] != static_cast<uint8_t>(Opcode::Header)) {
    throw BagError(fmt::format("{}: offset 8: first record has opcode 0x{:02x}, expected Header (0x01)",
                               name, buf[0]));
  }
  const uint64_t header_len = load_u64(buf.data() + 1);
  file_->read_at(kMcapMagic.size() + kRecordPrefix, header_len, buf);
  {
    ByteReader r(buf, name, kMcapMagic.size() + kRecordPrefix, "Header");
    summary_.header = parse_header(r);
  }

  uint64_t pos = 0;
  while (pos < summary.size()) {
    const uint64_t at = footer.summary_start + pos;
    if (summary.size() - pos < kRecordPrefix) {
      throw BagError(fmt::format("{}: offset {}: summary record header cut off", name, at));
    }
    const uint8_t opcode = summary[pos];
    const uint64_t len = load_u64(summary.data() + pos + 1);
    if (len > summary.size() - pos - kRecordPrefix) {
      throw BagError(fmt::format("{}: offset {}: summary {} record declares {} bytes, {} left", name,
                                 at, opcode_name(opcode), len, summary.size() - pos - kRecordPrefix));
    }
    ByteReader r(std::span<const uint8_t>(summary).subspan(pos + kRecordPrefix, len), name,
                 at + kRecordPrefix, opcode_name(opcode));
    switch (static_cast<Opcode>(opcode)) {
      case Opcode::Schema: {
        McapSchema s = parse_schema(r);
        summary_.schemas[s.id] = std::move(s);
        break;
      }
      case Opcode::Channel: {
        McapChannel c = parse_channel(r);
        summary_.channels[c.id] = std::move(c);
        break;
      }
      case Opcode::Statistics: summary_.statistics = parse_statistics(r); break;
      case Opcode::ChunkIndex: {
        McapChunkIndex c = parse_chunk_index(r);
        if (c.chunk_start_offset >= footer.summary_start ||
            c.chunk_length > footer.summary_start - c.chunk_start_offset) {
          r.fail(fmt::format("chunk at offset {} with length {} lies outside the data section",
                             c.chunk_start_offset, c.chunk_length));
        }
        summary_.chunk_indexes.push_back(std::move(c));
        break;
      }
      default: break;  // SummaryOffset, indexes of attachments/metadata, unknown opcodes
    }
    pos += kRecordPrefix + len;
  }
  for (const auto& [id, c] : summary_.channels) {
    if (c.schema_id != 0 && summary_.schemas.count(c.schema_id) == 0) {
      throw BagError(fmt::format("{}: summary: channel {} (\"{}\") refers to unknown schema id {}",
                                 name, id, c.topic, c.schema_id));
    }
  }
}

McapIndexedReader::~McapIndexedReader() = default;

const std::string& McapIndexedReader::file_name() const { return file_->name(); }

McapMessageCursor McapIndexedReader::messages(const McapReadFilter& filter) const
{
  return McapMessageCursor(*this, filter);
}

namespace {

// std::push_heap builds a max-heap: "less" means "comes later".
template <class P>
bool later(const P& a, const P& b)
{
  if (a.log_time != b.log_time) return a.log_time > b.log_time;
  if (a.chunk_offset != b.chunk_offset) return a.chunk_offset > b.chunk_offset;
  return a.offset_in_chunk > b.offset_in_chunk;
}

}  // namespace

McapMessageCursor::McapMessageCursor(const McapIndexedReader& reader, const McapReadFilter& filter)
    : reader_(&reader), filter_(filter), wanted_channel_(65536, filter.topics.empty())
{
  for (const auto& [id, c] : reader.summary_.channels) {
    if (std::find(filter.topics.begin(), filter.topics.end(), c.topic) != filter.topics.end()) {
      wanted_channel_[id] = true;
    }
  }
  for (const McapChunkIndex& c : reader.summary_.chunk_indexes) {
    if (c.message_end_time_ns < filter.start_time_ns || c.message_start_time_ns >= filter.end_time_ns) {
      continue;
    }
    bool any = c.message_index_offsets.empty();  // no message indexes: must look inside
    for (const auto& [channel, offset] : c.message_index_offsets) {
      any = any || wanted_channel_[channel];
    }
    if (any) {
      chunks_.push_back(&c);
    }
  }
  std::sort(chunks_.begin(), chunks_.end(), [](const McapChunkIndex* a, const McapChunkIndex* b) {
    if (a->message_start_time_ns != b->message_start_time_ns) {
      return a->message_start_time_ns < b->message_start_time_ns;
    }
    return a->chunk_start_offset < b->chunk_start_offset;
  });
}

void McapMessageCursor::load_chunk(const McapChunkIndex& index)
{
  const InputFile& file = *reader_->file_;
  file.read_at(index.chunk_start_offset, index.chunk_length, record_);
  if (record_.size() < kRecordPrefix || record_[0] != static_cast<uint8_t>(Opcode::Chunk) ||
      load_u64(record_.data() + 1) != index.chunk_length - kRecordPrefix) {
    throw BagError(fmt::format("{}: offset {}: ChunkIndex points to opcode 0x{:02x} with length {}, "
                               "expected a Chunk of {} bytes",
                               file.name(), index.chunk_start_offset,
                               record_.empty() ? 0 : record_[0],
                               record_.size() < kRecordPrefix ? 0 : load_u64(record_.data() + 1),
                               index.chunk_length));
  }
  ByteReader r(std::span<const uint8_t>(record_).subspan(kRecordPrefix), file.name(),
               index.chunk_start_offset + kRecordPrefix, "Chunk");
  const ChunkRecord chunk = parse_chunk(r);
  open_chunk(chunk, file.name(), index.chunk_start_offset, buffer_,
             [&](uint8_t op, ByteReader& br, uint64_t offset_in_chunk) {
               if (op != static_cast<uint8_t>(Opcode::Message)) {
                 return;
               }
               Pending p;
               const auto data = parse_message(br, p.message);
               const uint64_t t = p.message.log_time_ns;
               if (!wanted_channel_[p.message.channel_id] || t < filter_.start_time_ns ||
                   t >= filter_.end_time_ns) {
                 return;
               }
               if (reader_->summary_.channels.count(p.message.channel_id) == 0) {
                 br.fail(fmt::format("message refers to channel id {} that the summary does not list",
                                     p.message.channel_id));
               }
               p.message.data.assign(data.begin(), data.end());
               p.log_time = t;
               p.chunk_offset = index.chunk_start_offset;
               p.offset_in_chunk = offset_in_chunk;
               heap_.push_back(std::move(p));
               std::push_heap(heap_.begin(), heap_.end(), later<Pending>);
             });
}

bool McapMessageCursor::next(McapMessage& out)
{
  // A chunk may hold messages older than what the heap has: load every chunk that starts no later
  // than the oldest pending message before returning it.
  while (next_chunk_ < chunks_.size() &&
         (heap_.empty() || chunks_[next_chunk_]->message_start_time_ns <= heap_.front().log_time)) {
    load_chunk(*chunks_[next_chunk_++]);
  }
  if (heap_.empty()) {
    return false;
  }
  std::pop_heap(heap_.begin(), heap_.end(), later<Pending>);
  out = std::move(heap_.back().message);
  heap_.pop_back();
  return true;
}

}  // namespace evrace::bag
