#pragma once
// metadata.yaml contents from the summaries of a rosbag2 folder's MCAP files: what the recorder
// writes at the end of a recording and what `evrace bag recover` rewrites after recover_mcap().

#include <filesystem>
#include <string>
#include <vector>

#include "evrace/bag/rosbag2_metadata.hpp"

namespace evrace::bag {

// Version 5, storage "mcap": per-file starting time, duration and message count, topics (type from
// the schema name, offered_qos_profiles from the channel metadata) with their counts summed over
// the files. relative_files are relative to folder, in recording order. Throws BagError when a
// file has no summary (recover it first).
BagMetadata metadata_from_mcap_files(const std::filesystem::path& folder,
                                     const std::vector<std::string>& relative_files);

}  // namespace evrace::bag
