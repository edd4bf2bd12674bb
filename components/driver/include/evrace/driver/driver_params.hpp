#pragma once
// The driver's parameters (node name "driver"), loaded from params/driver.yaml with core's
// ParamFile. The defaults live here only; the table (driver_param_table) gives unit, range and
// description of each key.

#include <memory>
#include <string>
#include <vector>

#include "evrace/core/interfaces.hpp"
#include "evrace/driver/driver_loop.hpp"
#include "evrace/driver/event_source.hpp"
#include "evrace/driver/synthetic_source.hpp"

namespace evrace::core {
class ParamFile;
template <typename Config>
class ParamTable;
}

namespace evrace::driver {

// Source "sim" (registered by evrace_sim_source): `file` names the simulator's params file
// (params/sim.yaml layout; "" = the built-in defaults).
struct SimSourceParams {
  double duration_s = 60.0;  // simulated seconds per pass (loop restarts the same seed)
  long seed = -1;            // -1 = the seed of the sim params file
};

struct DriverParams {
  // "synthetic" (embedded gate stream), "file", or a name registered with register_source()
  // (source_registry.hpp; evrace drive registers "bag").
  std::string source = "synthetic";
  std::string file;                  // recording (source "file") or bag (source "bag") to play
  std::string bag_topic{core::topics::kEvents};  // source "bag": topic played; "" = the first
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
  SimSourceParams sim;               // "sim.duration_s", "sim.seed" (source "sim")
};

// Every driver key with unit, range and description: what the loader checks, and the source of
// params/driver.yaml and the README's table (`evrace params driver`).
const core::ParamTable<DriverParams>& driver_param_table();

// Reads every driver key from the file, checks types, ranges and combinations, and calls finish()
// (unknown keys are errors). Throws core::ParamError naming the source, key and value; source must
// be built in or already registered (register before loading).
DriverParams load_driver_params(core::ParamFile& file);
// Convenience: path may be empty (defaults only); overrides are "key:=value" (ROS -p syntax).
DriverParams load_driver_params(const std::string& path, const std::vector<std::string>& overrides);

DriverLoopConfig loop_config(const DriverParams& params);
// The configured source: built-in, else the registered factory for params.source. Throws
// events::FormatError for a file that cannot be opened, core::ParamError naming the key and value
// for a source that is neither built in nor registered.
std::unique_ptr<EventSource> make_source(const DriverParams& params);

// Quotes a string as a YAML scalar for an override ("file:=" + yaml_quote(path)).
std::string yaml_quote(const std::string& text);

}  // namespace evrace::driver
