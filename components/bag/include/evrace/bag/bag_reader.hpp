#pragma once
// One way to read any bag the player accepts: a rosbag2 folder (metadata.yaml + .mcap or .db3
// files, read in the order of relative_file_paths), a single .mcap file (indexed when it has a
// summary, streamed otherwise) or a single .db3 file. Messages come in log-time order per file.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

namespace evrace::bag {

struct BagTopic {
  std::string name;
  std::string type;
  std::string serialization_format;  // "cdr"
  std::string offered_qos_profiles;  // YAML text, may be ""
  uint64_t message_count = 0;        // 0 when the storage does not say
};

struct BagMessage {
  const BagTopic* topic = nullptr;  // owned by the reader
  uint64_t log_time_ns = 0;
  std::vector<uint8_t> data;  // CDR with its encapsulation header
};

class BagReader {
 public:
  virtual ~BagReader() = default;
  virtual std::vector<BagTopic> topics() const = 0;
  // false at the end. Throws BagError on corrupt data.
  virtual bool next(BagMessage& out) = 0;
};

// Throws BagError naming the path (missing metadata.yaml, unknown storage_identifier, ...).
std::unique_ptr<BagReader> open_bag(const std::filesystem::path& path);

}  // namespace evrace::bag
