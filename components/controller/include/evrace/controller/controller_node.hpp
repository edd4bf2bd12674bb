#pragma once
// The controller as a DDS node. Inputs: evrace_msgs/TargetGate (/planner/target) and
// evrace_msgs/RaceStatus (/planner/race_status), ROS default QoS; PX4's /fmu/out/vehicle_odometry,
// /fmu/out/vehicle_status and /fmu/out/vehicle_command_ack, best effort (as PX4 writes them).
// Outputs: /fmu/in/offboard_control_mode (the heartbeat, every tick), /fmu/in/trajectory_setpoint
// and /fmu/in/vehicle_command (px4_msgs v1.15), and geometry_msgs/TwistStamped on
// /controller/cmd_vel (the body FLU setpoint, ROS convention) while racing.
//
// One control thread owns the law and the offboard link (under mutex_, which no DDS call is made
// under: listeners hold their reader's lock while they wait for it): it ticks at rate_hz, and at
// once when a new target arrives (so a window's decision reaches PX4 without waiting for the next tick). The
// link starts (arming) once PX4's vehicle_status has been seen. A detections publisher that
// disappears (the planner's writer unmatched) counts as the detector's liveliness lost: hover.
// Latency per target: TargetGate stamp (the window's last event, system clock) -> setpoint
// published, and the stage before it (stamp -> target received); the first is also published on
// /diagnostics as "controller: event_to_setpoint" (WARN when p99 > 20 ms, the target).

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "evrace/controller/control_law.hpp"
#include "evrace/controller/controller_params.hpp"
#include "evrace/controller/offboard_link.hpp"
#include "evrace/core/diagnostics.hpp"
#include "evrace/core/participant.hpp"
#include "evrace/core/publisher.hpp"
#include "evrace/core/stats.hpp"
#include "evrace/core/subscriber.hpp"
#include "evrace/msgs/checked_pubsub_type.hpp"
#include "evrace_msgs/msg/RaceStatusPubSubTypes.h"
#include "evrace_msgs/msg/TargetGatePubSubTypes.h"
#include "geometry_msgs/msg/TwistStampedPubSubTypes.h"
#include "px4_msgs/msg/OffboardControlModePubSubTypes.h"
#include "px4_msgs/msg/TrajectorySetpointPubSubTypes.h"
#include "px4_msgs/msg/VehicleCommandAckPubSubTypes.h"
#include "px4_msgs/msg/VehicleCommandPubSubTypes.h"
#include "px4_msgs/msg/VehicleOdometryPubSubTypes.h"
#include "px4_msgs/msg/VehicleStatusPubSubTypes.h"

namespace evrace::controller {

struct ControllerNodeCounters {
  uint64_t ticks = 0;
  uint64_t targets = 0;            // TargetGate messages received
  uint64_t rejected_targets = 0;   // boxes the law refused (non-finite, outside the image)
  uint64_t odometry = 0;
  uint64_t rejected_odometry = 0;  // not NED
  uint64_t status = 0;
  uint64_t acks = 0;
  uint64_t denied_acks = 0;        // PX4 answered anything but ACCEPTED
  uint64_t commands_sent = 0;
  uint64_t publish_failures = 0;
  uint64_t liveliness_lost = 0;    // the planner's writer went away while racing
  uint64_t deadline_missed = 0;    // /planner/target deadline periods without a target (QoS)
  FlightPhase phase = FlightPhase::Idle;
  Mode mode = Mode::Hover;
  ControlCounters law;
};

class ControllerNode {
 public:
  template <class T>
  using Checked = msgs::CheckedPubSubType<T>;
  using TargetPubSub = Checked<evrace_msgs::msg::TargetGatePubSubType>;
  using StatusPubSub = Checked<evrace_msgs::msg::RaceStatusPubSubType>;
  using OdometryPubSub = Checked<px4_msgs::msg::VehicleOdometryPubSubType>;
  using VehicleStatusPubSub = Checked<px4_msgs::msg::VehicleStatusPubSubType>;
  using AckPubSub = Checked<px4_msgs::msg::VehicleCommandAckPubSubType>;

  static core::ParticipantOptions default_participant();

  // Throws on bad params (std::invalid_argument) or DDS configuration (core::DdsError).
  ControllerNode(const ControllerNodeParams& params,
                 core::ParticipantOptions participant = default_participant());
  ~ControllerNode();
  ControllerNode(const ControllerNode&) = delete;
  ControllerNode& operator=(const ControllerNode&) = delete;

  void start();  // subscribes and starts the control thread
  void stop();   // idempotent; the heartbeat stops with it (PX4 then leaves offboard)

  ControllerNodeCounters counters() const;
  // Planner writers found whose QoS cannot match (e.g. no deadline offered; params/qos).
  std::uint64_t target_incompatible_qos() const { return target_sub_ ? target_sub_->incompatible_qos() : 0; }
  // TargetGate stamp -> setpoint published (system clock), this window / the whole run.
  core::StatsSnapshot take_latency_window();
  core::StatsSnapshot total_latency();
  // TargetGate stamp -> received: the stages before the controller (detector, planner, DDS).
  core::StatsSnapshot take_input_latency_window();
  const core::Participant& participant() const { return *participant_; }

 private:
  struct TickOutputs {
    OffboardOutputs link;
    bool racing = false;
    Setpoint body;
    std::optional<int64_t> target_stamp_ns;  // a target arrived since the last tick
  };
  void on_target(const evrace_msgs::msg::TargetGate& msg);
  void on_target_deadline_missed();
  void run();
  TickOutputs tick(int64_t now_ns, bool planner_matched);  // under mutex_, no DDS calls
  bool publish(const TickOutputs& outputs);                // without mutex_

  ControllerNodeParams params_;
  std::unique_ptr<core::Participant> participant_;
  std::unique_ptr<core::Publisher<px4_msgs::msg::OffboardControlModePubSubType>> heartbeat_pub_;
  std::unique_ptr<core::Publisher<px4_msgs::msg::TrajectorySetpointPubSubType>> setpoint_pub_;
  std::unique_ptr<core::Publisher<px4_msgs::msg::VehicleCommandPubSubType>> command_pub_;
  std::unique_ptr<core::Publisher<geometry_msgs::msg::TwistStampedPubSubType>> cmd_vel_pub_;
  std::unique_ptr<core::Subscriber<TargetPubSub>> target_sub_;
  std::unique_ptr<core::Subscriber<StatusPubSub>> race_status_sub_;
  std::unique_ptr<core::Subscriber<OdometryPubSub>> odometry_sub_;
  std::unique_ptr<core::Subscriber<VehicleStatusPubSub>> vehicle_status_sub_;
  std::unique_ptr<core::Subscriber<AckPubSub>> ack_sub_;

  mutable std::mutex mutex_;  // everything below
  std::condition_variable wake_;
  ImageBasedController law_;
  OffboardLink link_;
  Setpoint setpoint_;
  bool have_vehicle_status_ = false;
  bool race_finished_ = false;
  bool target_pending_ = false;      // a target arrived since the last tick
  int64_t pending_stamp_ns_ = 0;     // its window's last event
  bool planner_seen_ = false;        // the planner's writer was matched once
  bool targets_since_deadline_ = false;  // a target came since the last missed deadline
  ControllerNodeCounters counters_;
  bool stop_ = false;
  int64_t start_ns_ = 0;             // monotonic origin of the link's microseconds
  core::RateLatencyStats latency_;
  core::RateLatencyStats total_latency_;
  core::RateLatencyStats input_latency_;
  core::RateLatencyStats diag_latency_;  // /diagnostics "controller: event_to_setpoint"
  std::unique_ptr<core::DiagnosticsPublisher> diagnostics_;
  std::thread thread_;
};

}  // namespace evrace::controller
