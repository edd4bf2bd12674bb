#pragma once
// The simulator facade: scene + trajectory + camera + event model -> a stream of time-ordered
// events in chunks, plus gate boxes at a fixed label rate; and a writer of one recording in the
// N-AU-DR layout (<stem>_td.dat + <stem>_bbox.npy, SPEC.md section 6).
//
// Sampling (flow_px_per_sample > 0, the default): after each sample the next interval is chosen
// so that no image point moves by more than flow_px_per_sample pixels, from the analytic optic
// flow bound of the camera's linear and angular velocity and the nearest depth in view (ESIM's
// bound; the event model interpolates every pixel's log intensity linearly in between).
// flow_px_per_sample = 0 selects the older bound: no pixel's filtered log intensity should change
// by more than change_fraction of the smaller threshold, from the last step's largest change
// (it sits at max_rate_hz whenever any edge moves). Either way bounded by
// [1 / max_rate_hz, 1 / min_rate_hz]. Label ticks do not add samples: a tick between samples gets
// a visibility-only render of its own (Renderer::render_visibility, occlusion buffer included),
// a tick on a sample uses that sample's render.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "evrace/events/boxes.hpp"
#include "evrace/events/event.hpp"
#include "evrace/sim/camera.hpp"
#include "evrace/sim/event_model.hpp"
#include "evrace/sim/labels.hpp"
#include "evrace/sim/renderer.hpp"
#include "evrace/sim/scene.hpp"
#include "evrace/sim/trajectory.hpp"

namespace evrace::sim {

struct CameraConfig {
  uint32_t width = 240;     // [px] 16..4096
  uint32_t height = 180;    // [px] 16..4096
  double hfov_deg = 90.0;   // (0, 180); 60 = the DAVIS240 lens of the paper's real set
  double vfov_deg = 73.7;   // (0, 180); 90 x 73.7 = square pixels at 240 x 180; 50 for the lens
  double uptilt_deg = 0.0;  // optical axis above body x [deg] -60..60
  double near_m = 0.05;     // [m] 0.001..1
};

struct SamplingConfig {
  double flow_px_per_sample = 1.0;  // [px] largest image motion per sample, 0..16; 0 = log bound
  double change_fraction = 0.5;  // largest log change per sample / threshold, 0.01..4 (flow 0)
  double min_rate_hz = 100;      // [Hz] slowest sampling, 1..1e6
  double max_rate_hz = 2000;     // [Hz] fastest sampling, >= min_rate_hz
  double label_rate_hz = 100;    // [Hz] boxes, 1..1e4
};

struct SceneConfig {
  Room room;
  Lights lights;
  double white_dn = 200;  // [grey levels] albedo 1 at light level 1
  GateLayoutConfig layout;
  bool gates_moved = false;      // apply move_gates() to the layout ("gatemoved" recordings)
  double move_shift_m = 1.0;     // [m] for gates_moved
  double move_yaw_rad = 0.5;     // [rad] for gates_moved
};

enum class TrajectoryKind { Random, Spin, RaceLine };

struct TrajectoryConfig {
  TrajectoryKind kind = TrajectoryKind::Random;
  RandomPathConfig random;
  double spin_rate_radps = 1.0;     // [rad/s] spin
  double spin_height_m = 1.5;       // [m] spin, at the room centre
  double race_speed_mps = 3.0;      // [m/s] race line
};

struct SimConfig {
  CameraConfig camera;
  RenderConfig render;  // uptilt is taken from camera.uptilt_deg
  EventModelConfig events;
  LabelConfig labels;
  SamplingConfig sampling;
  SceneConfig scene;
  TrajectoryConfig trajectory;
  uint64_t seed = 1;
};

// Throws std::invalid_argument naming the first parameter out of range.
void validate(const SimConfig& config);

// Scene and trajectory from the configuration; seeds derived from `seed` (layout, moves, path).
Scene build_scene(const SceneConfig& config, uint64_t seed);
std::unique_ptr<Trajectory> build_trajectory(const TrajectoryConfig& config, const Scene& scene,
                                             uint64_t seed);
PinholeCamera build_camera(const CameraConfig& config);

struct SimulatorStats {
  uint64_t samples = 0;        // full renders, each an event-model step (and the first one)
  uint64_t labels = 0;         // label ticks
  uint64_t label_renders = 0;  // visibility-only renders for ticks between samples
  uint64_t boxes = 0;
  double render_s = 0;       // wall time spent rendering
  double events_s = 0;       // wall time in the event model
  double max_flow_pxps = 0;  // largest optic-flow bound seen [px/s]
};

class Simulator {
 public:
  // Uses config.scene/trajectory only through the given scene and trajectory.
  Simulator(Scene scene, std::shared_ptr<const Trajectory> trajectory, const SimConfig& config);
  // Everything from one configuration (build_scene + build_trajectory).
  explicit Simulator(const SimConfig& config);

  // Simulates up to t_end_ns (sensor time from 0) and appends the events (time ordered, each
  // chunk continuing the previous) and the boxes of every label tick <= t_end_ns. The output does
  // not depend on how a run is cut into calls (the last sample may pass t_end_ns; its later
  // events wait for the next call).
  void run_until(int64_t t_end_ns, std::vector<events::Event>& events,
                 std::vector<events::Box>& boxes);

  int64_t time_ns() const { return delivered_ns_; }  // events and boxes delivered up to here
  const Scene& scene() const { return scene_; }
  const PinholeCamera& camera() const { return camera_; }
  const Frame& last_frame() const { return frame_; }  // the latest sample (may be past time_ns())
  const EventModelStats& event_stats() const { return model_.stats(); }
  const SimulatorStats& stats() const { return stats_; }
  events::Resolution resolution() const { return {camera_.width, camera_.height}; }

 private:
  void render_at(int64_t t_ns);
  void label_at(int64_t t_ns, std::vector<events::Box>& boxes);
  void label_ticks_up_to(int64_t t_ns, std::vector<events::Box>& boxes);
  double flow_bound_pxps(int64_t t_ns) const;  // image motion bound at t from the trajectory

  SimConfig config_;
  Scene scene_;
  std::shared_ptr<const Trajectory> trajectory_;
  PinholeCamera camera_;
  Renderer renderer_;
  EventModel model_;
  Frame frame_;
  Frame label_frame_;  // visibility of a label tick between samples
  int64_t next_label_ns_ = 0;
  int64_t delivered_ns_ = 0;                // the last run_until end
  std::vector<events::Event> pending_;      // events of the last step after delivered_ns_
  std::vector<events::Event> step_events_;  // one step's events
  int64_t dt_ns_ = 0;
  SimulatorStats stats_;
};

struct RecordingSummary {
  std::filesystem::path events_path;  // <stem>_td.dat
  std::filesystem::path boxes_path;   // <stem>_bbox.npy
  uint64_t events = 0;
  uint64_t boxes = 0;
};

// Runs `sim` for duration_s and writes <stem>_td.dat and <stem>_bbox.npy (events streamed in
// chunks of chunk_s). Throws events::FormatError (from the writers) naming the file on failure.
RecordingSummary write_recording(Simulator& sim, const std::filesystem::path& stem,
                                 double duration_s, double chunk_s = 0.05);
// Same, calling on_chunk(events, boxes, chunk end time [ns]) after each chunk is simulated (the
// boxes are those of that chunk's label ticks), e.g. for previews and progress.
using RecordingChunkFn = std::function<void(std::span<const events::Event>,
                                            std::span<const events::Box>, int64_t)>;
RecordingSummary write_recording(Simulator& sim, const std::filesystem::path& stem,
                                 double duration_s, double chunk_s, const RecordingChunkFn& on_chunk);

}  // namespace evrace::sim
