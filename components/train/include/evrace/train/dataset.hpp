#pragma once
// N-AU-DR-layout data sets (SPEC.md section 6): a folder of recordings <stem>_td.dat, each with
// its boxes <stem>_bbox.npy, optionally split into train/ val/ test/ subfolders.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace evrace::train {

struct Recording {
  std::filesystem::path events;  // <stem>_td.dat (any format open_reader knows)
  std::filesystem::path boxes;   // <stem>_bbox.npy
  std::string stem;              // file name without "_td.dat"
  std::string light;             // light level from the name: "100", "50", "varied", ... or "" (none)
};

// The light level a file name carries ("..._50light_gatemoved_td.dat" -> "50"), "" if none.
std::string light_level_of(const std::string& file_name);

// Table I's groups: "100%", "50%", and "varied/other" for everything else (including no level).
std::string light_group(const std::string& light);

// The recordings directly inside `folder` (not recursive), sorted by stem. Throws
// std::runtime_error naming the folder if it does not exist or holds no *_td.* recording, and
// naming the events file if its _bbox.npy is missing.
std::vector<Recording> scan_recordings(const std::filesystem::path& folder);

// `dir/split` if that subfolder exists, else `dir` itself when split is "train" (a flat folder
// is all training data), else an empty path (no such split).
std::filesystem::path split_folder(const std::filesystem::path& dir, const std::string& split);

}  // namespace evrace::train
