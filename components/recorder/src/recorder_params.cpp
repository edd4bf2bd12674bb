#include "evrace/recorder/recorder_params.hpp"

#include <ctime>

#include <fmt/core.h>

#include "evrace/core/params.hpp"

namespace evrace::recorder {

RecorderParams load_recorder_params(core::ParamFile& f) {
  RecorderParams p;
  f.get("output", p.output);
  f.get("topics", p.topics);
  f.get("namespaces", p.namespaces);
  f.get("compression", p.compression, {"zstd", "lz4", "none"});
  f.get("chunk_size_bytes", p.chunk_size_bytes, core::Range{1024, 1024.0 * 1024 * 1024});
  f.get("sync_chunks", p.sync_chunks);
  f.get("max_bag_size_bytes", p.max_bag_size_bytes, core::Range{0, 1e15});
  f.get("max_bag_duration_s", p.max_bag_duration_s, core::Range{0, 1e7});
  f.get("max_queue_bytes", p.max_queue_bytes, core::Range{1024 * 1024, 64e9});
  f.get("diagnostics_period_s", p.diagnostics_period_s, core::Range{0, 3600});
  f.finish();
  for (const std::string& t : p.topics) {
    if (t.empty() || t[0] != '/') {
      throw core::ParamError(fmt::format("{}: recorder.topics entry '{}' is not an absolute ROS name",
                                         f.source(), t));
    }
  }
  for (const std::string& n : p.namespaces) {
    if (n.empty() || n[0] != '/') {
      throw core::ParamError(fmt::format(
          "{}: recorder.namespaces entry '{}' is not an absolute namespace", f.source(), n));
    }
  }
  return p;
}

RecorderParams load_recorder_params(const std::string& path, const std::vector<std::string>& overrides) {
  core::ParamFile f = path.empty() ? core::ParamFile::empty("recorder") : core::ParamFile::load(path, "recorder");
  f.apply_overrides(overrides);
  return load_recorder_params(f);
}

std::string default_bag_name() {
  const std::time_t now = std::time(nullptr);
  std::tm local{};
  localtime_r(&now, &local);
  char text[64];
  std::strftime(text, sizeof text, "rosbag2_%Y_%m_%d-%H_%M_%S", &local);
  return text;
}

}  // namespace evrace::recorder
