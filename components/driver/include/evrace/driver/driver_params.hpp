#pragma once
// The driver's parameters (node name "driver"), loaded from params/driver.yaml with core's
// ParamFile. The defaults live here only; the table (driver_param_table) gives unit, range and
// description of each key. A registered source's own keys ("bag.topic", "sim.seed") are not
// here: the source registers them as its params section (source_registry.hpp), and the loader
// keeps what each section loaded in source_sections.

#include <any>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "evrace/core/interfaces.hpp"
#include "evrace/core/param_table.hpp"
#include "evrace/driver/driver_loop.hpp"
#include "evrace/driver/event_source.hpp"
#include "evrace/driver/synthetic_source.hpp"

namespace evrace::driver {

struct DriverParams {
  // "synthetic" (embedded gate stream), "file", or a name registered with register_source()
  // (source_registry.hpp; evrace drive registers "bag" and "sim").
  std::string source = "synthetic";
  std::string file;                  // recording (source "file"), bag ("bag"), sim params ("sim")
  std::string mode = "real_time";    // "real_time", "rate" (scaled by rate), "afap"
  double rate = 1.0;                 // playback speed factor for mode "rate"
  bool loop = false;                 // restart at the end of the source
  long period_us = 1000;             // packet length in sensor time; 0 = cut by count
  unsigned long events_per_packet = 0;  // cut by count when > 0 (period_us must then be 0)
  std::string encoding = "evt3";     // payload encoding: "evt3" or "mono"
  std::string topic{core::topics::kEvents};
  std::string frame_id = "event_camera";
  unsigned sensor_width = 0;         // for files that declare no size (text); 0 = from the file
  unsigned sensor_height = 0;
  unsigned long read_chunk_events = 16384;
  double diagnostics_period_s = 1.0;
  SyntheticConfig synthetic;         // "synthetic.rate_eps", ".duration_s", ".seed", ...
  // Source name -> what its registered params section loaded (every registered source's, not only
  // the selected one's); make_source() hands the selected one to the factory.
  std::map<std::string, std::any> source_sections;
};

// The driver's own keys with unit, range and description: what the loader checks first.
const core::ParamTable<DriverParams>& driver_param_table();

// Everything the driver's params file documents: the driver's own keys, then the section of each
// registered source (sorted by name), and the comments of their map keys ("synthetic", "sim").
struct DriverParamDocs {
  std::vector<core::ParamDoc> docs;
  std::vector<std::pair<std::string, std::string>> sections;
};
DriverParamDocs driver_param_docs();
// params/driver.yaml and the README's table (`evrace params driver [--markdown]`): register the
// sources first, or their keys are missing.
std::string driver_params_yaml();
std::string driver_params_markdown();

// Reads every driver key from the file, then every registered source's section (whichever source
// is selected), checks types, ranges and combinations, and calls finish() (unknown keys are
// errors; a key under the name of a source that is not registered says so). Throws
// core::ParamError naming the source, key and value; source must be built in or already
// registered (register before loading).
DriverParams load_driver_params(core::ParamFile& file);
// Convenience: path may be empty (defaults only); overrides are "key:=value" (ROS -p syntax).
DriverParams load_driver_params(const std::string& path, const std::vector<std::string>& overrides);

DriverLoopConfig loop_config(const DriverParams& params);
// The configured source: built-in, else the registered factory for params.source, given its
// section from params.source_sections (the section's defaults for hand-built params). Throws
// events::FormatError for a file that cannot be opened, core::ParamError naming the key and value
// for a source that is neither built in nor registered.
std::unique_ptr<EventSource> make_source(const DriverParams& params);

// Quotes a string as a YAML scalar for an override ("file:=" + yaml_quote(path)).
std::string yaml_quote(const std::string& text);

}  // namespace evrace::driver
