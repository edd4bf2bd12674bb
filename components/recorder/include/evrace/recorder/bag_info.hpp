#pragma once
// What `evrace bag info` prints (the layout of `ros2 bag info`) and what `evrace bag recover` does.

#include <cstdint>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

#include "evrace/bag/rosbag2_metadata.hpp"

namespace evrace::recorder {

struct BagInfo {
  bag::BagMetadata metadata;        // for a single file: built from it
  std::vector<std::string> files;   // paths as given/listed
  uint64_t size_bytes = 0;          // on disk, all files
  std::set<std::string> chunk_compression;  // MCAP chunk compression seen ("zstd", "lz4", "none")
};

// A rosbag2 folder (metadata.yaml), a .mcap (its summary) or a .db3 (a full read).
// Throws bag::BagError naming the file (missing metadata.yaml, no summary: run recover, ...).
BagInfo read_bag_info(const std::filesystem::path& path);
std::string format_bag_info(const BagInfo& info);

struct RecoverReport {
  std::vector<std::string> lines;  // one per file: what was kept and why it stopped
  uint64_t messages = 0;
};

// recover_mcap_in_place on every .mcap of a rosbag2 folder (the files listed in metadata.yaml, or
// when it is missing, <folder>/*.mcap in name order), or on one .mcap file; then rewrites the
// folder's metadata.yaml from the recovered summaries. Throws bag::BagError.
RecoverReport recover_bag(const std::filesystem::path& path);

}  // namespace evrace::recorder
