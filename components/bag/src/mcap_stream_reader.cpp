#include <fmt/format.h>

#include <algorithm>

#include "crc32.hpp"
#include "evrace/bag/bag_error.hpp"
#include "evrace/bag/mcap_reader.hpp"
#include "input_file.hpp"
#include "mcap_chunk.hpp"
#include "mcap_records.hpp"

namespace evrace::bag {
namespace {

std::string hex_bytes(const std::vector<uint8_t>& b)
{
  std::string s;
  for (uint8_t v : b) {
    s += fmt::format("{}{:02x}", s.empty() ? "" : " ", v);
  }
  return s;
}

}  // namespace

McapStreamReader::McapStreamReader(const std::filesystem::path& path)
    : file_(std::make_unique<InputFile>(path))
{
  if (file_->size() < kMcapMagic.size()) {
    throw BagError(fmt::format("{}: offset 0: not an MCAP file: {} bytes, shorter than the magic",
                               file_->name(), file_->size()));
  }
  file_->read_at(0, kMcapMagic.size(), body_);
  if (!std::equal(kMcapMagic.begin(), kMcapMagic.end(), body_.begin())) {
    throw BagError(fmt::format("{}: offset 0: not an MCAP file: magic is {}, expected 89 4d 43 41 "
                               "50 30 0d 0a",
                               file_->name(), hex_bytes(body_)));
  }
  data_crc_ = crc32(body_);
  pos_ = kMcapMagic.size();
}

McapStreamReader::~McapStreamReader() = default;

void McapStreamReader::stop(bool complete, const std::string& reason)
{
  done_ = true;
  end_.complete = complete;
  end_.offset = pos_;
  end_.reason = reason;
}

bool McapStreamReader::next(McapMessage& out)
{
  while (pending_next_ >= pending_.size()) {
    pending_.clear();
    pending_next_ = 0;
    if (done_ || !read_record()) {
      return false;
    }
  }
  out = std::move(pending_[pending_next_++]);
  ++messages_returned_;
  return true;
}

bool McapStreamReader::read_record()
{
  const uint64_t left = file_->size() - pos_;
  if (left == 0) {
    stop(false, in_summary_ ? "file ends inside the summary (no Footer)"
                            : "file ends before DataEnd (no summary): truncated");
    return false;
  }
  if (left < kRecordPrefix) {
    stop(false, fmt::format("file ends inside a record header ({} bytes left)", left));
    return false;
  }
  std::vector<uint8_t> prefix;
  file_->read_at(pos_, kRecordPrefix, prefix);
  const uint8_t opcode = prefix[0];
  const uint64_t len = load_u64(prefix.data() + 1);
  if (len > left - kRecordPrefix) {
    stop(false, fmt::format("file ends inside a {} record (opcode 0x{:02x}) that declares {} bytes, "
                            "{} left",
                            opcode_name(opcode), opcode, len, left - kRecordPrefix));
    return false;
  }
  record_offset_ = pos_;
  file_->read_at(pos_ + kRecordPrefix, len, body_);
  const uint64_t record_end = pos_ + kRecordPrefix + len;

  if (!in_summary_) {
    if (opcode == static_cast<uint8_t>(Opcode::DataEnd)) {
      ByteReader r(body_, file_->name(), pos_ + kRecordPrefix, "DataEnd");
      const uint32_t stored = r.u32("data_section_crc");
      if (stored != 0 && stored != data_crc_) {
        throw BagError(fmt::format("{}: offset {}: data section CRC mismatch: stored 0x{:08x}, "
                                   "computed 0x{:08x}",
                                   file_->name(), pos_, stored, data_crc_));
      }
      in_summary_ = true;
      summary_start_ = record_end;
      pos_ = record_end;
      return true;
    }
    Crc32 c(data_crc_);
    c.update(prefix);
    c.update(body_);
    data_crc_ = c.value();
    handle_data_record(opcode, body_);
    pos_ = record_end;
    return true;
  }

  if (opcode == static_cast<uint8_t>(Opcode::Footer)) {
    ByteReader r(body_, file_->name(), pos_ + kRecordPrefix, "Footer");
    const McapFooter footer = parse_footer(r);
    Crc32 c(summary_crc_);
    c.update(prefix);
    c.update(std::span<const uint8_t>(body_).first(16));
    if (footer.summary_crc != 0 && footer.summary_crc != c.value()) {
      throw BagError(fmt::format("{}: offset {}: summary CRC mismatch: stored 0x{:08x}, computed "
                                 "0x{:08x}",
                                 file_->name(), pos_, footer.summary_crc, c.value()));
    }
    pos_ = record_end;
    std::vector<uint8_t> magic;
    if (file_->size() - pos_ < kMcapMagic.size()) {
      stop(false, "file ends before the trailing magic");
      return false;
    }
    file_->read_at(pos_, kMcapMagic.size(), magic);
    if (!std::equal(kMcapMagic.begin(), kMcapMagic.end(), magic.begin())) {
      throw BagError(fmt::format("{}: offset {}: trailing magic is {}, expected 89 4d 43 41 50 30 0d 0a",
                                 file_->name(), pos_, hex_bytes(magic)));
    }
    pos_ += kMcapMagic.size();
    stop(true, "");
    return false;
  }
  Crc32 c(summary_crc_);
  c.update(prefix);
  c.update(body_);
  summary_crc_ = c.value();
  handle_summary_record(opcode, body_);
  pos_ = record_end;
  return true;
}

void McapStreamReader::handle_data_record(uint8_t opcode, const std::vector<uint8_t>& body)
{
  const std::string& name = file_->name();
  const uint64_t body_offset = pos_ + kRecordPrefix;
  ByteReader r(body, name, body_offset, opcode_name(opcode));
  if (!header_seen_ && opcode != static_cast<uint8_t>(Opcode::Header)) {
    throw BagError(fmt::format("{}: offset {}: first record is {} (opcode 0x{:02x}), expected Header",
                               name, pos_, opcode_name(opcode), opcode));
  }
  auto add_schema = [&](ByteReader& br) {
    McapSchema s = parse_schema(br);
    if (s.id == 0) {
      br.fail("schema id 0 is reserved");
    }
    schemas_[s.id] = std::move(s);
  };
  auto add_channel = [&](ByteReader& br) {
    McapChannel c = parse_channel(br);
    if (c.schema_id != 0 && schemas_.count(c.schema_id) == 0) {
      br.fail(fmt::format("channel {} (\"{}\") refers to unknown schema id {}", c.id, c.topic,
                          c.schema_id));
    }
    channels_[c.id] = std::move(c);
  };
  auto add_message = [&](ByteReader& br) {
    McapMessage m;
    const auto data = parse_message(br, m);
    if (channels_.count(m.channel_id) == 0) {
      br.fail(fmt::format("message refers to unknown channel id {}", m.channel_id));
    }
    m.data.assign(data.begin(), data.end());
    pending_.push_back(std::move(m));
  };

  switch (static_cast<Opcode>(opcode)) {
    case Opcode::Header:
      if (header_seen_) {
        r.fail("a second Header record");
      }
      header_ = parse_header(r);
      header_seen_ = true;
      return;
    case Opcode::Schema: add_schema(r); return;
    case Opcode::Channel: add_channel(r); return;
    case Opcode::Message: add_message(r); return;
    case Opcode::Chunk: {
      const ChunkRecord chunk = parse_chunk(r);
      if (!first_compression_) {
        first_compression_ = chunk.compression;
      }
      open_chunk(chunk, name, pos_, chunk_buffer_, [&](uint8_t op, ByteReader& br, uint64_t) {
        switch (static_cast<Opcode>(op)) {
          case Opcode::Schema: add_schema(br); return;
          case Opcode::Channel: add_channel(br); return;
          case Opcode::Message: add_message(br); return;
          default: ++unknown_records_; return;  // only these three belong in chunks; skip others
        }
      });
      chunk_message_ends_.push_back(messages_returned_ + pending_.size());
      return;
    }
    case Opcode::Footer:
      r.fail("Footer before DataEnd");
    default:
      if (opcode < static_cast<uint8_t>(Opcode::Header) || opcode > static_cast<uint8_t>(Opcode::DataEnd)) {
        ++unknown_records_;  // the spec: readers skip records with unknown opcodes
      }
      return;  // MessageIndex, Attachment, Metadata, ...: nothing to do when streaming
  }
}

void McapStreamReader::handle_summary_record(uint8_t opcode, const std::vector<uint8_t>& body)
{
  ByteReader r(body, file_->name(), pos_ + kRecordPrefix, opcode_name(opcode));
  if (opcode == static_cast<uint8_t>(Opcode::Statistics)) {
    summary_statistics_ = parse_statistics(r);
  } else if (opcode < static_cast<uint8_t>(Opcode::Header) ||
             opcode > static_cast<uint8_t>(Opcode::DataEnd)) {
    ++unknown_records_;
  }
}

}  // namespace evrace::bag
