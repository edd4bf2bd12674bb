#pragma once
// Reading MCAP files.
// - McapStreamReader: record by record from the start, validating every CRC (chunk uncompressed
//   CRC, data section CRC, summary CRC) and skipping records with unknown opcodes, as the spec
//   asks. A truncated file yields the messages of every complete record and reports where it
//   stopped (end()).
// - McapIndexedReader: from the summary (Schemas, Channels, Statistics, ChunkIndexes), messages in
//   log-time order with a topic filter and a time range; needs a file with a summary (a truncated
//   file has none: recover_mcap() restores it).
// Every error is a BagError naming the file, the byte offset and the bad value.

#include <cstdint>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "evrace/bag/mcap_types.hpp"

namespace evrace::bag {

class InputFile;

// How a streaming read ended.
struct StreamEnd {
  bool complete = false;    // magic, records, DataEnd, summary, Footer and magic all read
  uint64_t offset = 0;      // where reading stopped (start of the first incomplete record)
  std::string reason;       // empty when complete, else e.g. "file ends inside a Chunk record"
};

class McapStreamReader {
 public:
  // Opens the file and checks the leading magic. Throws BagError.
  explicit McapStreamReader(const std::filesystem::path& path);
  ~McapStreamReader();

  // The next message in file order (chunks opened as they come). false at the end of the data
  // or at a truncation (then end().complete is false). Throws BagError on corruption.
  bool next(McapMessage& out);

  const McapHeader& header() const { return header_; }
  const std::map<uint16_t, McapSchema>& schemas() const { return schemas_; }
  const std::map<uint16_t, McapChannel>& channels() const { return channels_; }
  const StreamEnd& end() const { return end_; }
  // Offset of the record being read (or of the chunk whose messages are being returned).
  uint64_t record_offset() const { return record_offset_; }
  // Compression of the first chunk seen ("" when none).
  const std::optional<std::string>& first_chunk_compression() const { return first_compression_; }
  // Chunk boundaries seen so far: index i is the number of messages returned before chunk i ended.
  const std::vector<uint64_t>& chunk_message_ends() const { return chunk_message_ends_; }
  uint64_t unknown_records_skipped() const { return unknown_records_; }
  // The Statistics record of the summary, when the read got that far.
  const std::optional<McapStatistics>& summary_statistics() const { return summary_statistics_; }

 private:
  bool read_record();  // false when the file ends (truncated or complete)
  void stop(bool complete, const std::string& reason);
  void handle_data_record(uint8_t opcode, const std::vector<uint8_t>& body);
  void handle_summary_record(uint8_t opcode, const std::vector<uint8_t>& body);

  std::unique_ptr<InputFile> file_;
  McapHeader header_;
  bool header_seen_ = false;
  std::map<uint16_t, McapSchema> schemas_;
  std::map<uint16_t, McapChannel> channels_;
  uint64_t pos_ = 0;
  uint64_t record_offset_ = 0;
  bool in_summary_ = false;
  bool done_ = false;
  StreamEnd end_;
  uint32_t data_crc_ = 0;
  uint32_t summary_crc_ = 0;
  uint64_t summary_start_ = 0;
  std::vector<uint8_t> body_;
  std::vector<uint8_t> chunk_buffer_;
  std::vector<McapMessage> pending_;
  size_t pending_next_ = 0;
  uint64_t messages_returned_ = 0;
  std::vector<uint64_t> chunk_message_ends_;
  std::optional<std::string> first_compression_;
  uint64_t unknown_records_ = 0;
  std::optional<McapStatistics> summary_statistics_;
};

// Which messages McapIndexedReader::messages() returns.
struct McapReadFilter {
  std::vector<std::string> topics;  // empty: every topic
  uint64_t start_time_ns = 0;       // log time >= start
  uint64_t end_time_ns = std::numeric_limits<uint64_t>::max();  // log time < end
};

class McapMessageCursor;

class McapIndexedReader {
 public:
  // Reads the Footer, checks both magics and the summary CRC, parses the summary. Throws BagError
  // (a file without summary gets a message that points to `evrace bag recover`).
  explicit McapIndexedReader(const std::filesystem::path& path);
  ~McapIndexedReader();

  const McapSummary& summary() const { return summary_; }
  const std::string& file_name() const;
  // Messages in log-time order (ties: file order). The reader must outlive the cursor.
  McapMessageCursor messages(const McapReadFilter& filter = {}) const;

 private:
  friend class McapMessageCursor;
  std::unique_ptr<InputFile> file_;
  McapSummary summary_;
};

class McapMessageCursor {
 public:
  McapMessageCursor(const McapIndexedReader& reader, const McapReadFilter& filter);
  McapMessageCursor(McapMessageCursor&&) noexcept = default;
  // The next message, false when there are no more. Throws BagError on a corrupt chunk.
  bool next(McapMessage& out);

 private:
  struct Pending {
    uint64_t log_time = 0;
    uint64_t chunk_offset = 0;
    uint64_t offset_in_chunk = 0;
    McapMessage message;
  };
  void load_chunk(const McapChunkIndex& index);

  const McapIndexedReader* reader_;
  McapReadFilter filter_;
  std::vector<bool> wanted_channel_;  // by channel id
  std::vector<const McapChunkIndex*> chunks_;  // sorted by start time, then offset
  size_t next_chunk_ = 0;
  std::vector<Pending> heap_;
  std::vector<uint8_t> record_;
  std::vector<uint8_t> buffer_;
};

}  // namespace evrace::bag
