#include "evrace/bag/mcap_writer.hpp"

#include <algorithm>
#include <limits>

#include <fmt/format.h>

#include "compression.hpp"
#include "crc32.hpp"
#include "evrace/bag/bag_error.hpp"
#include "evrace/msgs/schemas.hpp"
#include "mcap_records.hpp"
#include "output_file.hpp"

namespace evrace::bag {

McapWriter::McapWriter(const std::filesystem::path& path, McapWriterOptions options)
    : path_(path), options_(std::move(options))
{
  if (options_.chunk_size_bytes == 0) {
    throw BagError(fmt::format("{}: chunk_size_bytes must be > 0", path_.string()));
  }
  file_ = std::make_unique<OutputFile>(path_);
  std::vector<uint8_t> head(kMcapMagic.begin(), kMcapMagic.end());
  RecordBuilder b(head);
  append_header(b, McapHeader{options_.profile, options_.library});
  append(head);
}

McapWriter::~McapWriter()
{
  try {
    close();
  } catch (const std::exception&) {
    // A destructor must not throw; call close() to see the error.
  }
}

void McapWriter::check_usable() const
{
  if (failed_) {
    throw BagError(fmt::format("{}: writer is unusable after an earlier write error", path_.string()));
  }
  if (closed_) {
    throw BagError(fmt::format("{}: writer is closed", path_.string()));
  }
}

void McapWriter::append(std::span<const uint8_t> bytes)
{
  try {
    file_->append(bytes);
  } catch (const BagError&) {
    failed_ = true;  // the file still ends at the previous record group: recoverable
    throw;
  }
  Crc32 c(data_crc_);
  c.update(bytes);
  data_crc_ = c.value();
}

uint64_t McapWriter::bytes_written() const { return file_->size(); }

uint16_t McapWriter::add_schema(const std::string& name, const std::string& encoding,
                                const std::string& data)
{
  check_usable();
  for (const McapSchema& s : schemas_) {
    if (s.name == name && s.encoding == encoding && s.data == data) {
      return s.id;
    }
  }
  if (schemas_.size() >= std::numeric_limits<uint16_t>::max()) {
    throw BagError(fmt::format("{}: too many schemas ({})", path_.string(), schemas_.size()));
  }
  McapSchema s{static_cast<uint16_t>(schemas_.size() + 1), name, encoding, data};
  scratch_.clear();
  RecordBuilder b(scratch_);
  append_schema(b, s);
  append(scratch_);
  schemas_.push_back(std::move(s));
  return schemas_.back().id;
}

uint16_t McapWriter::add_ros2_schema(const std::string& ros_type)
{
  std::string text;
  try {
    text = evrace::msgs::ros2msg_schema(ros_type);
  } catch (const std::exception& e) {
    throw BagError(fmt::format("{}: no ros2msg schema for type \"{}\": {}", path_.string(), ros_type,
                               e.what()));
  }
  return add_schema(ros_type, "ros2msg", text);
}

uint16_t McapWriter::add_channel(uint16_t schema_id, const std::string& topic,
                                 const std::string& message_encoding,
                                 const std::map<std::string, std::string>& metadata)
{
  check_usable();
  if (schema_id > schemas_.size()) {  // 0: a channel without schema
    throw BagError(fmt::format("{}: channel \"{}\": unknown schema id {}", path_.string(), topic,
                               schema_id));
  }
  if (channels_.size() >= std::numeric_limits<uint16_t>::max()) {
    throw BagError(fmt::format("{}: too many channels ({})", path_.string(), channels_.size()));
  }
  McapChannel c{static_cast<uint16_t>(channels_.size()), schema_id, topic, message_encoding, metadata};
  scratch_.clear();
  RecordBuilder b(scratch_);
  append_channel(b, c);
  append(scratch_);
  channels_.push_back(std::move(c));
  next_sequence_.push_back(0);
  statistics_.channel_message_counts[channels_.back().id] = 0;
  return channels_.back().id;
}

void McapWriter::write(uint16_t channel_id, uint64_t log_time_ns, uint64_t publish_time_ns,
                       std::span<const uint8_t> data, std::optional<uint32_t> sequence)
{
  check_usable();
  if (channel_id >= channels_.size()) {
    throw BagError(fmt::format("{}: message for unknown channel id {} ({} channels)", path_.string(),
                               channel_id, channels_.size()));
  }
  const uint32_t seq = sequence ? *sequence : next_sequence_[channel_id];
  next_sequence_[channel_id] = seq + 1;
  if (chunk_.empty()) {
    chunk_start_time_ = log_time_ns;
    chunk_end_time_ = log_time_ns;
  }
  chunk_start_time_ = std::min(chunk_start_time_, log_time_ns);
  chunk_end_time_ = std::max(chunk_end_time_, log_time_ns);
  chunk_message_index_[channel_id].emplace_back(log_time_ns, chunk_.size());
  RecordBuilder b(chunk_);
  append_message(b, channel_id, seq, log_time_ns, publish_time_ns, data);

  if (statistics_.message_count == 0) {
    statistics_.message_start_time_ns = log_time_ns;
    statistics_.message_end_time_ns = log_time_ns;
  }
  statistics_.message_start_time_ns = std::min(statistics_.message_start_time_ns, log_time_ns);
  statistics_.message_end_time_ns = std::max(statistics_.message_end_time_ns, log_time_ns);
  ++statistics_.message_count;
  ++statistics_.channel_message_counts[channel_id];

  if (chunk_.size() >= options_.chunk_size_bytes) {
    flush_chunk();
  }
}

void McapWriter::flush_chunk()
{
  check_usable();
  if (chunk_.empty()) {
    return;
  }
  compress(options_.compression, chunk_, compressed_);
  McapChunkIndex index;
  index.message_start_time_ns = chunk_start_time_;
  index.message_end_time_ns = chunk_end_time_;
  index.chunk_start_offset = file_->size();
  index.compression = compression_name(options_.compression);
  index.compressed_size = compressed_.size();
  index.uncompressed_size = chunk_.size();

  // Chunk and its message indexes go out in one write, so a failure leaves no half group.
  scratch_.clear();
  RecordBuilder b(scratch_);
  const size_t r = b.begin_record(Opcode::Chunk);
  b.u64(chunk_start_time_);
  b.u64(chunk_end_time_);
  b.u64(chunk_.size());
  b.u32(crc32(chunk_));
  b.str(index.compression);
  b.u64(compressed_.size());
  b.bytes(compressed_);
  b.end_record(r);
  index.chunk_length = scratch_.size();
  for (const auto& [channel, entries] : chunk_message_index_) {
    index.message_index_offsets[channel] = index.chunk_start_offset + b.size();
    append_message_index(b, channel, entries);
  }
  index.message_index_length = scratch_.size() - index.chunk_length;
  append(scratch_);
  if (options_.sync_chunks) {
    file_->sync();
  }
  chunk_indexes_.push_back(std::move(index));
  ++statistics_.chunk_count;
  chunk_.clear();
  chunk_message_index_.clear();
}

void McapWriter::close()
{
  if (closed_ || failed_) {
    if (file_) {
      file_->close();
    }
    closed_ = true;
    return;
  }
  flush_chunk();

  std::vector<uint8_t> tail;
  RecordBuilder b(tail);
  const size_t de = b.begin_record(Opcode::DataEnd);
  b.u32(data_crc_);
  b.end_record(de);

  const uint64_t summary_start = file_->size() + tail.size();
  struct Group {
    Opcode opcode;
    uint64_t start;
    uint64_t length;
  };
  std::vector<Group> groups;
  auto group = [&](Opcode op, auto&& emit) {
    const size_t start = tail.size();
    emit();
    if (tail.size() > start) {
      groups.push_back({op, file_->size() + start, tail.size() - start});
    }
  };
  group(Opcode::Schema, [&] {
    for (const McapSchema& s : schemas_) append_schema(b, s);
  });
  group(Opcode::Channel, [&] {
    for (const McapChannel& c : channels_) append_channel(b, c);
  });
  statistics_.schema_count = static_cast<uint16_t>(schemas_.size());
  statistics_.channel_count = static_cast<uint32_t>(channels_.size());
  group(Opcode::Statistics, [&] { append_statistics(b, statistics_); });
  group(Opcode::ChunkIndex, [&] {
    for (const McapChunkIndex& c : chunk_indexes_) append_chunk_index(b, c);
  });
  const uint64_t summary_offset_start = file_->size() + tail.size();
  for (const Group& g : groups) {
    const size_t r = b.begin_record(Opcode::SummaryOffset);
    b.u8(static_cast<uint8_t>(g.opcode));
    b.u64(g.start);
    b.u64(g.length);
    b.end_record(r);
  }
  b.u8(static_cast<uint8_t>(Opcode::Footer));
  b.u64(8 + 8 + 4);
  b.u64(summary_start);
  b.u64(summary_offset_start);
  // The summary CRC covers the summary, the summary offsets and the footer up to summary_crc.
  const size_t summary_pos = static_cast<size_t>(summary_start - file_->size());
  b.u32(crc32(std::span<const uint8_t>(tail).subspan(summary_pos)));
  tail.insert(tail.end(), kMcapMagic.begin(), kMcapMagic.end());
  try {
    file_->append(tail);
    file_->sync();
  } catch (const BagError&) {
    failed_ = true;
    file_->close();
    throw;
  }
  file_->close();
  closed_ = true;
}

}  // namespace evrace::bag
