#pragma once
// Writes an MCAP file the way `ros2 bag record -s mcap` does: Header (profile "ros2"), Schema and
// Channel records, Message records in compressed Chunks each followed by its MessageIndex records,
// DataEnd with the data section CRC, then a summary (Schemas, Channels, Statistics, ChunkIndexes),
// SummaryOffsets and a Footer with the summary CRC.
//
// Crash safety: Schemas and Channels are written out when added; each chunk goes to the file as
// soon as it is finished (and is fdatasync'ed when sync_chunks is set), so a SIGKILL or power loss
// loses at most the open chunk. recover_mcap() (mcap_recover.hpp) restores the summary.

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "evrace/bag/mcap_types.hpp"

namespace evrace::bag {

class OutputFile;

struct McapWriterOptions {
  Compression compression = Compression::Zstd;
  uint64_t chunk_size_bytes = 4 * 1024 * 1024;  // uncompressed; ros2 bag's default is 4 MiB
  bool sync_chunks = true;                      // fdatasync after each chunk
  std::string profile = "ros2";
  std::string library = "evrace_bag 0.1";
};

class McapWriter {
 public:
  // Creates (truncates) the file and writes magic + Header. Throws BagError.
  McapWriter(const std::filesystem::path& path, McapWriterOptions options = {});
  ~McapWriter();  // closes if close() was not called; never throws
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  // A schema; returns its id (1, 2, ...). The same name+encoding+data returns the same id.
  uint16_t add_schema(const std::string& name, const std::string& encoding, const std::string& data);
  // The ros2msg schema of a ROS type ("pkg/msg/Type") from evrace::msgs::ros2msg_schema.
  // Throws BagError for a type evrace does not know.
  uint16_t add_ros2_schema(const std::string& ros_type);
  // A channel; returns its id (0, 1, ...). schema_id: from add_schema, or 0 for none.
  uint16_t add_channel(uint16_t schema_id, const std::string& topic,
                       const std::string& message_encoding,
                       const std::map<std::string, std::string>& metadata = {});

  // Appends a message to the open chunk (finishing it when it reaches chunk_size_bytes).
  // sequence: when not given, a per-channel counter starting at 0.
  void write(uint16_t channel_id, uint64_t log_time_ns, uint64_t publish_time_ns,
             std::span<const uint8_t> data, std::optional<uint32_t> sequence = std::nullopt);
  // Finishes the open chunk now (no-op when it is empty).
  void flush_chunk();
  // Finishes the open chunk and writes DataEnd, the summary, Footer and magic. Idempotent.
  void close();

  const McapStatistics& statistics() const { return statistics_; }
  uint64_t bytes_written() const;  // on disk so far
  const std::filesystem::path& path() const { return path_; }
  const McapWriterOptions& options() const { return options_; }

 private:
  void append(std::span<const uint8_t> bytes);  // to the data section (updates its CRC)
  void check_usable() const;

  std::filesystem::path path_;
  McapWriterOptions options_;
  std::unique_ptr<OutputFile> file_;
  bool closed_ = false;
  bool failed_ = false;
  uint32_t data_crc_ = 0;  // CRC of the data section so far
  std::vector<McapSchema> schemas_;
  std::vector<McapChannel> channels_;
  std::vector<uint32_t> next_sequence_;
  McapStatistics statistics_;
  std::vector<McapChunkIndex> chunk_indexes_;
  // The open chunk: uncompressed Message records and per-channel (log_time, offset) indexes.
  std::vector<uint8_t> chunk_;
  std::map<uint16_t, std::vector<std::pair<uint64_t, uint64_t>>> chunk_message_index_;
  uint64_t chunk_start_time_ = 0;
  uint64_t chunk_end_time_ = 0;
  std::vector<uint8_t> scratch_;
  std::vector<uint8_t> compressed_;
};

}  // namespace evrace::bag
