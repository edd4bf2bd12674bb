#include "evrace/train/dataset.hpp"

#include <algorithm>
#include <cctype>
#include <stdexcept>

#include <fmt/core.h>

namespace evrace::train {

namespace fs = std::filesystem;

std::string light_level_of(const std::string& file_name) {
  // The token before "light" between underscores: "_100light", "_variedlight".
  const std::string key = "light";
  size_t pos = file_name.find(key);
  while (pos != std::string::npos) {
    size_t begin = pos;
    while (begin > 0 && std::isalnum(static_cast<unsigned char>(file_name[begin - 1]))) --begin;
    if (begin < pos && begin > 0 && file_name[begin - 1] == '_') return file_name.substr(begin, pos - begin);
    pos = file_name.find(key, pos + 1);
  }
  return "";
}

std::string light_group(const std::string& light) {
  if (light == "100") return "100%";
  if (light == "50") return "50%";
  return "varied/other";
}

std::vector<Recording> scan_recordings(const fs::path& folder) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) {
    throw std::runtime_error(fmt::format("data set {}: not a folder", folder.string()));
  }
  std::vector<Recording> out;
  for (const fs::directory_entry& entry : fs::directory_iterator(folder)) {
    if (!entry.is_regular_file()) continue;
    const std::string name = entry.path().filename().string();
    const size_t td = name.rfind("_td.");
    if (td == std::string::npos || td == 0) continue;
    Recording r;
    r.events = entry.path();
    r.stem = name.substr(0, td);
    r.boxes = folder / (r.stem + "_bbox.npy");
    if (!fs::is_regular_file(r.boxes, ec)) {
      throw std::runtime_error(fmt::format("data set {}: {} has no boxes file {}", folder.string(), name,
                                           r.boxes.filename().string()));
    }
    r.light = light_level_of(name);
    out.push_back(std::move(r));
  }
  if (out.empty()) {
    throw std::runtime_error(
        fmt::format("data set {}: no recordings (<stem>_td.dat with <stem>_bbox.npy) in this folder", folder.string()));
  }
  std::sort(out.begin(), out.end(), [](const Recording& a, const Recording& b) { return a.stem < b.stem; });
  return out;
}

fs::path split_folder(const fs::path& dir, const std::string& split) {
  std::error_code ec;
  if (fs::is_directory(dir / split, ec)) return dir / split;
  if (split == "train") return dir;
  return {};
}

}  // namespace evrace::train
