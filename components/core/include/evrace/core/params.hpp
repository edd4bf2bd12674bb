#pragma once
// Parameters from YAML files in the ROS 2 params-file layout:
//
//   detector:                 # node name ("/detector", "/ns/detector" and "/**/detector" match
//   too)
//     ros__parameters:
//       window_events: 10000  # [events] 1..1e6
//       nms: {iou: 0.1}       # nested maps are read with dotted names: "nms.iou"
//   /**:                      # wildcard: parameters for every node (applied first)
//     ros__parameters: {use_sim_time: false}
//
// A component fills its own struct (the struct holds the defaults, nowhere else):
//   ParamFile f = ParamFile::load("params/detector.yaml", "detector");
//   f.apply_overrides(cli_overrides);              // "-p key:=value", ROS style
//   f.get("window_events", cfg.window_events, Range{1, 1'000'000});
//   f.finish();                                    // unknown keys are errors (typos)
// Every error is a ParamError naming the source, the key and the bad value.

#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace evrace::core {

class ParamError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Inclusive numeric bounds, checked after the type conversion.
struct Range {
  double min;
  double max;
};

class ParamFile {
 public:
  // Reads `path` and selects the sections for `node_name`. Throws ParamError when the file cannot
  // be read, has a YAML syntax error (with line:column), has the wrong layout, or has no section
  // for the node (neither its own nor "/**").
  static ParamFile load(const std::string& path, std::string_view node_name);
  // Same, from text in memory; `source_name` stands in for the file name in messages.
  static ParamFile from_string(std::string_view yaml, std::string_view node_name,
                               std::string_view source_name = "<string>");
  // No file: only overrides (or nothing) and the struct defaults.
  static ParamFile empty(std::string_view node_name);
  // The node's file at `path` ("" = defaults only) with "key:=value" overrides applied.
  static ParamFile open(const std::string& path, std::string_view node_name,
                        const std::vector<std::string>& overrides);

  // Applies "key:=value" overrides (ROS `-p` syntax); value is parsed as YAML ("[1, 2]", "'txt'").
  void apply_overrides(const std::vector<std::string>& overrides);

  // Each get() leaves `out` untouched when the key is absent and returns whether it was present.
  // Wrong type, out of range or not in `allowed`: ParamError.
  bool get(std::string_view key, bool& out);
  bool get(std::string_view key, int& out, std::optional<Range> range = std::nullopt);
  bool get(std::string_view key, long& out, std::optional<Range> range = std::nullopt);
  bool get(std::string_view key, unsigned& out, std::optional<Range> range = std::nullopt);
  bool get(std::string_view key, unsigned long& out, std::optional<Range> range = std::nullopt);
  bool get(std::string_view key, float& out, std::optional<Range> range = std::nullopt);
  bool get(std::string_view key, double& out, std::optional<Range> range = std::nullopt);
  bool get(std::string_view key, std::string& out, const std::vector<std::string>& allowed = {});
  bool get(std::string_view key, std::vector<int>& out, std::optional<Range> range = std::nullopt);
  bool get(std::string_view key, std::vector<long>& out, std::optional<Range> range = std::nullopt);
  bool get(std::string_view key, std::vector<double>& out,
           std::optional<Range> range = std::nullopt);
  bool get(std::string_view key, std::vector<std::string>& out);

  bool has(std::string_view key) const;
  // Throws ParamError listing every node-specific key that no get() read. Keys of the "/**"
  // section are shared by all nodes, so a node may ignore them.
  void finish() const;
  // The node-specific keys that no get() has read yet, sorted: what finish() would reject (a
  // loader that reads in parts can say more about them first).
  std::vector<std::string> unread_keys() const;

  const std::string& node_name() const;
  const std::string& source() const;

  ParamFile(ParamFile&&) noexcept;
  ParamFile& operator=(ParamFile&&) noexcept;
  ~ParamFile();

 private:
  struct Impl;
  explicit ParamFile(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace evrace::core
