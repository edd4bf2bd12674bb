#pragma once
// The recorder's parameters (node name "recorder"), from params/recorder.yaml with core's
// ParamFile. Defaults live here only; the table (recorder_param_table) documents each key.

#include <cstdint>
#include <string>
#include <vector>

namespace evrace::core {
class ParamFile;
template <typename Config>
class ParamTable;
}

namespace evrace::recorder {

struct RecorderParams {
  std::string output;                    // bag folder; "" = rosbag2_YYYY_MM_DD-HH_MM_SS
  std::vector<std::string> topics;       // exact ROS names
  std::vector<std::string> namespaces;   // everything under these; topics and namespaces empty = all
  std::string compression = "zstd";      // chunk compression: zstd, lz4, none
  unsigned long chunk_size_bytes = 4 * 1024 * 1024;
  bool sync_chunks = true;               // fdatasync each chunk (crash safety)
  unsigned long max_bag_size_bytes = 0;  // split when a file reaches this size; 0 = never
  double max_bag_duration_s = 0;         // split after this much log time per file; 0 = never
  unsigned long max_queue_bytes = 256UL * 1024 * 1024;  // listener -> writer hand-over; full = back-pressure
  double diagnostics_period_s = 1.0;     // 0 = no /diagnostics
};

// Every recorder key with unit, range and description: what the loader checks, and the source of
// params/recorder.yaml and the README's table (`evrace params recorder`).
const core::ParamTable<RecorderParams>& recorder_param_table();

// Reads every recorder key, checks types and ranges, calls finish(). Throws core::ParamError.
RecorderParams load_recorder_params(core::ParamFile& file);
RecorderParams load_recorder_params(const std::string& path, const std::vector<std::string>& overrides);

// rosbag2's default folder name for a recording started now (local time).
std::string default_bag_name();

}  // namespace evrace::recorder
