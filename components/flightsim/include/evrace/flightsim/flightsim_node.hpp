#pragma once
// The flight simulator as a real-time DDS participant (node "flightsim"): the simulated PX4
// drone, the room and its event camera, for the stack's controller, planner and detector nodes.
//
//   subscribes  /fmu/in/offboard_control_mode, /fmu/in/trajectory_setpoint, /fmu/in/vehicle_command
//               (px4_msgs, fallback profile evrace_sensor_reader: best effort matches any writer)
//   publishes   /fmu/out/vehicle_odometry, /fmu/out/vehicle_status, /fmu/out/vehicle_command_ack
//               (px4_msgs, evrace_sensor_writer: PX4's writers are best effort),
//               /flightsim/odometry (nav_msgs/Odometry, "map" ENU -> "base_link" FLU, sensor),
//               /flightsim/race_status (evrace_msgs/RaceStatus, the referee's truth, default QoS),
//               /event_camera/events (event_camera_msgs/EventPacket, sensor)
//
// Clocks: PX4's time (every px4_msgs timestamp, the emulator's heartbeat and setpoint ages) is
// microseconds on the steady clock since start(), read under the emulator's lock. Sim time (the
// physics, the camera, the referee) advances by physics_dt_s per step and follows the steady
// clock: a late step is caught up (counted in overruns); behind by more than kMaxCatchUpS the rest
// is given up (clock_slips, slipped_s) and sim time runs behind. Header stamps are the system
// clock: start_time_ns() (core::now_ns() at start()) + the sim time of the data (an EventPacket's
// first event, the odometry's step).
//
// Threads: the DDS listeners only hand their message to the PX4 emulator under a mutex (an
// acknowledgement is queued, published by the worker); one worker steps physics, camera and
// referee and publishes. Nothing throws on either thread after construction: bad input is counted
// (Px4Counters, listener_errors) and a worker failure ends the run (error()).
//
// The run ends when the referee says finished or crashed, at time_limit_s of sim time, or when
// the vehicle has landed and disarmed after having flown; the worker then goes on publishing for
// linger_s and stops (finished()). stop() ends it at once.

#include <Eigen/Core>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "evrace/core/participant.hpp"
#include "evrace/events/event.hpp"
#include "evrace/flightsim/flightsim_params.hpp"
#include "evrace/flightsim/px4_emulator.hpp"
#include "evrace/flightsim/referee.hpp"
#include "evrace/flightsim/track.hpp"

namespace evrace::flightsim {

struct FlightsimNodeOptions {
  core::ParticipantOptions participant = default_participant();
  core::QosLookup lookup = core::QosLookup::topic_then_fallback;
  // Non-empty: an MJPG .avi of the event frames with the detector's boxes (/detector/detections),
  // the planner's target (/planner/target) and the truth (race_video.hpp), 15 fps of sim time.
  std::filesystem::path video;

  static core::ParticipantOptions default_participant() {
    core::ParticipantOptions p;
    p.node_name = "flightsim";
    return p;
  }
};

// Running: not ended yet. Stopped: stop() before any other end.
enum class FlightsimEnd { Running, Finished, Crashed, Timeout, Landed, Stopped };
std::string_view flightsim_end_name(FlightsimEnd end);  // "running", "finished", ...

struct FlightsimPathSample {  // the true path at ~20 Hz of sim time
  double t_s = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // [m] world ENU
  double yaw = 0;                                      // [rad] ENU, from east CCW
  double speed = 0;                                    // [m/s]
  // The planner's state as last seen on /planner/target (evrace_msgs/TargetGate STATE_*; 0 =
  // searching, also when no planner runs): for the trajectory picture only, never the referee.
  uint8_t target_state = 0;
};

struct FlightsimCounters {
  uint64_t steps = 0;           // physics steps
  uint64_t overruns = 0;        // steps taken late (caught up in one wake-up)
  uint64_t clock_slips = 0;     // times the worker gave up catching up
  double slipped_s = 0;         // sim time given up in total (sim time behind the steady clock)
  uint64_t events = 0;          // camera events produced
  uint64_t packets = 0;         // EventPackets published
  uint64_t packet_events = 0;   // events in them
  uint64_t odometry = 0;        // vehicle_odometry messages (as many /flightsim/odometry)
  uint64_t vehicle_status = 0;
  uint64_t acks = 0;
  uint64_t race_status = 0;
  uint64_t truth = 0;  // /flightsim/gate_truth messages
  uint64_t video_frames = 0;
  uint64_t video_dropped = 0;  // the encoder fell behind
  uint64_t publish_failures = 0;
  uint64_t samples_before_start = 0;  // /fmu/in samples received before start(): ignored
  uint64_t listener_errors = 0;       // exceptions caught on a listener thread
  uint64_t acks_dropped = 0;          // acknowledgement queue full (worker not keeping up)
  Px4Counters px4;                    // heartbeats, setpoints, rejected, commands, denied, losses
};

struct FlightsimStatus {  // a snapshot for status lines
  double sim_time_s = 0;
  uint8_t nav_state = 0;    // core::px4::kNavState*
  bool armed = false;
  bool on_ground = true;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  // [m] ENU
  double speed = 0;                                    // [m/s]
  int gates_in_order = 0;  // the referee's, over all laps
  int gates_total = 0;     // gates x laps
  int next_gate = 0;
  int laps_done = 0;
  FlightsimEnd end = FlightsimEnd::Running;
  FlightsimCounters counters;
};

struct FlightsimResult {  // complete once finished() (or after stop())
  std::string track;
  FlightsimEnd end = FlightsimEnd::Running;
  std::string reason;      // crash reason, time limit, landed, stopped
  int gates_in_order = 0;
  int gates_total = 0;
  int laps_done = 0;
  double end_time_s = 0;   // sim time when the race ended (before lingering)
  double sim_time_s = 0;   // sim time when the worker stopped
  std::optional<double> takeoff_s;  // sim time the vehicle first left the floor armed
  double race_time_s = 0;  // takeoff to finish (0 if not finished)
  double wall_s = 0;       // start() to the worker's end
  std::vector<GateCrossing> crossings;
  std::vector<FlightsimPathSample> path;
  FlightsimCounters counters;
};

// One endpoint of the node, for printing what it subscribes and publishes.
struct FlightsimEndpoint {
  std::string topic;    // resolved ROS name
  std::string type;     // ROS type "px4_msgs/msg/VehicleOdometry"
  std::string profile;  // the XML profile applied
};

class FlightsimNode {
 public:
  static constexpr double kPathSampleHz = 20;
  static constexpr double kMaxCatchUpS = 0.25;

  // Construction is configuration: track, vehicle, emulator, camera, referee, participant and
  // every endpoint. Throws std::invalid_argument (a bad setting), core::DdsError (XML, topics).
  explicit FlightsimNode(const FlightsimParams& params, FlightsimNodeOptions options = {});
  ~FlightsimNode();
  FlightsimNode(const FlightsimNode&) = delete;
  FlightsimNode& operator=(const FlightsimNode&) = delete;

  // Starts PX4's clock and the worker. Once only.
  void start();
  // Ends the run (FlightsimEnd::Stopped if it had not ended) and joins the worker. Idempotent.
  void stop();
  // The race ended (or the worker failed) and lingering is over: the worker has returned.
  bool finished() const { return finished_.load(); }
  bool wait_finished(std::chrono::milliseconds timeout) const;
  // The race has ended (finished, crashed, timeout, landed); the node may still be lingering.
  bool race_ended() const { return ended_.load(); }
  // What ended the worker (a bug, never bad input), or null.
  std::exception_ptr error() const;

  FlightsimStatus status() const;
  FlightsimResult result() const;
  FlightsimCounters counters() const { return status().counters; }

  const FlightsimParams& params() const { return params_; }
  const Track& track() const { return track_; }
  events::Resolution resolution() const;
  int64_t start_time_ns() const { return start_ns_.load(); }  // system clock at start(); 0 before
  std::vector<FlightsimEndpoint> subscriptions() const;
  std::vector<FlightsimEndpoint> publications() const;
  core::Participant& participant() { return *participant_; }

 private:
  struct Impl;
  void run();

  FlightsimParams params_;
  Track track_;
  // Declared before impl_: the endpoints in impl_ are destroyed before their participant.
  std::unique_ptr<core::Participant> participant_;
  std::unique_ptr<Impl> impl_;  // simulation state and DDS endpoints (flightsim_node.cpp)

  std::atomic<bool> started_{false};
  std::atomic<bool> stop_{false};
  std::atomic<bool> ended_{false};
  std::atomic<bool> finished_{false};
  std::atomic<int64_t> start_ns_{0};
  mutable std::mutex finished_mutex_;
  mutable std::condition_variable finished_cv_;
  mutable std::mutex error_mutex_;
  std::exception_ptr error_;
  std::thread worker_;
};

}  // namespace evrace::flightsim
