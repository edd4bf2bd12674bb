#pragma once
// Simulated datasets in the N-AU-DR layout (SPEC.md section 6), for `evrace datagen`:
//   OUT/train|val|test/<stem>_td.dat + <stem>_bbox.npy, OUT/manifest.json (every parameter of
//   every recording, the tool version).
// Each recording gets its own seed and parameters derived from the dataset seed and its index
// only, so the bytes do not depend on the number of worker threads.
// Presets:
//   Sim:      clean (the paper's simulated set): 90 deg FOV, nominal noise, one contrast threshold
//             per recording drawn in [threshold_min, threshold_max]; stem
//             "DD-MM-YYYY_HH-MM-SS_<unixtime>_<threshold>" (threshold with 2 decimals).
//   RealLike: stands in for the paper's real set: DAVIS240 lens (60 x 50 deg), more leak and shot
//             noise, more threshold mismatch, more hot pixels; light level 100 % / 50 % / varied
//             (slow sinusoidal change) in turn, gates moved for every other recording;
//             stem "DD-MM-YYYY_HH-MM-SS_<unixtime>_<100|50|varied>light[_gatemoved]".
// The date is synthetic (from the seed), never the wall clock.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "evrace/events/boxes.hpp"
#include "evrace/events/event.hpp"
#include "evrace/sim/simulator.hpp"

namespace evrace::sim {

enum class Preset { Sim, RealLike };
std::string_view preset_name(Preset preset);              // "sim", "real-like"
std::optional<Preset> parse_preset(std::string_view name);

struct DatasetOptions {
  Preset preset = Preset::Sim;
  uint32_t recordings = 1;      // 1..100000
  double duration_s = 60.0;     // [s] per recording, 0.05..3600
  uint64_t seed = 1;
  double split_train = 0.8;     // shares, >= 0, summing to 1 (+-1e-6)
  double split_val = 0.1;
  double split_test = 0.1;
  double threshold_min = 0.2;   // [log units] Sim preset threshold range
  double threshold_max = 0.5;
  SimConfig base;               // everything not varied per recording (e.g. from params/sim.yaml)
  std::string base_origin = "built-in defaults";  // where base came from (manifest)
  std::string tool_version;     // written to the manifest
};

// Throws std::invalid_argument naming the option and its value.
void validate(const DatasetOptions& options);

// The RealLike preset's sensor: the DAVIS240 with the paper's lens (60 x 50 deg) and its noisier
// pixel (mismatch, leak, shot noise, hot pixels), at the given nominal contrast threshold. Also
// the flight simulator's camera, so that the drone sees what the detector was trained on.
void apply_davis240_sensor(SimConfig& config, double threshold);

struct RecordingPlan {
  uint32_t index = 0;
  std::string split;            // "train", "val", "test"
  std::string stem;             // file name stem (no folder, no _td.dat)
  int64_t unix_time = 0;        // synthetic start time
  double threshold = 0;         // [log units] nominal ON = OFF threshold
  std::string light;            // RealLike: "100", "50", "varied"; Sim: ""
  bool gates_moved = false;
  SimConfig config;             // the complete configuration of this recording
};

// The recordings in index order. Deterministic in options.
std::vector<RecordingPlan> plan_dataset(const DatasetOptions& options);

// What a stem says (file names parse back). `threshold` for Sim names, `light` + `gates_moved`
// for RealLike names.
struct RecordingName {
  int day = 0, month = 0, year = 0, hour = 0, minute = 0, second = 0;
  int64_t unix_time = 0;
  std::optional<double> threshold;
  std::string light;
  bool gates_moved = false;
};
// Accepts a stem or a file name ending in _td.dat / _bbox.npy. nullopt when it does not follow
// either convention or the date disagrees with the unix time.
std::optional<RecordingName> parse_recording_name(std::string_view name);
// "DD-MM-YYYY_HH-MM-SS" (UTC) of a unix time.
std::string format_date(int64_t unix_time);

struct RecordingResult {
  std::filesystem::path events_path, boxes_path;
  uint64_t events = 0;
  uint64_t boxes = 0;
  uint64_t samples = 0;
  uint64_t dropped_rate = 0;
  double wall_s = 0;  // not written to the manifest (it would break byte-identical outputs)
};

// Called from worker threads (one recording per thread at a time) after every simulated chunk:
// recording index, the chunk's events and boxes, the chunk end time.
using ChunkObserver = std::function<void(const RecordingPlan& plan, std::span<const events::Event>,
                                         std::span<const events::Box>, int64_t t_end_ns)>;

struct DatasetRun {
  unsigned jobs = 1;                  // worker threads, 1..256
  ChunkObserver on_chunk;             // optional (previews)
  std::function<void(double simulated_s)> on_progress;  // optional, thread-safe callers: adds
};

// Writes every recording of `plans` under out_dir/<split>/ and returns the results in index order.
// out_dir and its split folders are created. Throws (first failure, naming the file) after the
// workers have stopped.
std::vector<RecordingResult> generate_recordings(const std::vector<RecordingPlan>& plans,
                                                 double duration_s,
                                                 const std::filesystem::path& out_dir,
                                                 const DatasetRun& run);

// manifest.json text: options, tool version, and per recording its file names, split, derived
// parameters, full configuration and event/box counts. Deterministic (sorted keys, no times).
std::string dataset_manifest(const DatasetOptions& options, const std::vector<RecordingPlan>& plans,
                             const std::vector<RecordingResult>& results);

// The configuration as a JSON text object (every SimConfig field), for manifests.
std::string config_json(const SimConfig& config);

}  // namespace evrace::sim
