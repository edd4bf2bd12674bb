#pragma once
// MCAP records as evrace uses them (MCAP format version 0, https://mcap.dev/spec): the magic, the
// opcodes and the decoded content of the records a ROS 2 bag contains.

#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace evrace::bag {

inline constexpr std::array<uint8_t, 8> kMcapMagic = {0x89, 'M', 'C', 'A', 'P', '0', '\r', '\n'};

enum class Opcode : uint8_t {
  Header = 0x01,
  Footer = 0x02,
  Schema = 0x03,
  Channel = 0x04,
  Message = 0x05,
  Chunk = 0x06,
  MessageIndex = 0x07,
  ChunkIndex = 0x08,
  Attachment = 0x09,
  AttachmentIndex = 0x0A,
  Statistics = 0x0B,
  Metadata = 0x0C,
  MetadataIndex = 0x0D,
  SummaryOffset = 0x0E,
  DataEnd = 0x0F,
};

// Chunk compression, named in the file as "", "zstd", "lz4" (LZ4 frame format).
enum class Compression { None, Zstd, Lz4 };
const char* compression_name(Compression compression);

struct McapHeader {
  std::string profile;  // "ros2"
  std::string library;
};

struct McapSchema {
  uint16_t id = 0;  // 0 is reserved ("no schema")
  std::string name;      // "pkg/msg/Type"
  std::string encoding;  // "ros2msg"
  std::string data;      // the schema text
};

struct McapChannel {
  uint16_t id = 0;
  uint16_t schema_id = 0;
  std::string topic;             // ROS name, "/event_camera/events"
  std::string message_encoding;  // "cdr"
  std::map<std::string, std::string> metadata;  // "offered_qos_profiles" -> YAML
};

struct McapMessage {
  uint16_t channel_id = 0;
  uint32_t sequence = 0;
  uint64_t log_time_ns = 0;
  uint64_t publish_time_ns = 0;
  std::vector<uint8_t> data;  // CDR with its 4-byte encapsulation header
};

struct McapStatistics {
  uint64_t message_count = 0;
  uint16_t schema_count = 0;
  uint32_t channel_count = 0;
  uint32_t attachment_count = 0;
  uint32_t metadata_count = 0;
  uint32_t chunk_count = 0;
  uint64_t message_start_time_ns = 0;
  uint64_t message_end_time_ns = 0;
  std::map<uint16_t, uint64_t> channel_message_counts;
};

struct McapChunkIndex {
  uint64_t message_start_time_ns = 0;
  uint64_t message_end_time_ns = 0;
  uint64_t chunk_start_offset = 0;  // file offset of the Chunk record's opcode
  uint64_t chunk_length = 0;        // the whole record, opcode and length included
  std::map<uint16_t, uint64_t> message_index_offsets;  // channel -> MessageIndex record offset
  uint64_t message_index_length = 0;  // all MessageIndex records after the chunk
  std::string compression;
  uint64_t compressed_size = 0;
  uint64_t uncompressed_size = 0;
};

struct McapFooter {
  uint64_t summary_start = 0;         // 0: no summary
  uint64_t summary_offset_start = 0;  // 0: no summary offsets
  uint32_t summary_crc = 0;           // 0: not computed
};

// What the summary section (or a full scan) says about a file.
struct McapSummary {
  McapHeader header;
  std::map<uint16_t, McapSchema> schemas;
  std::map<uint16_t, McapChannel> channels;
  McapStatistics statistics;
  std::vector<McapChunkIndex> chunk_indexes;  // in file order
};

}  // namespace evrace::bag
