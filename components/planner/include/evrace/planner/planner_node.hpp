#pragma once
// The race planner as a DDS node: subscribes vision_msgs/Detection2DArray (/detector/detections,
// ROS default QoS), runs RacePlanner on every message (one message = one event window; its stamp,
// the window's last event, is the planner's time) and publishes evrace_msgs/TargetGate
// (/planner/target) for each, plus evrace_msgs/RaceStatus (/planner/race_status) on every change
// and at status_rate_hz. Work happens on the DDS listener thread (a few microseconds per window);
// the status timer has its own thread. With a gate map (params gate_map: a file, gate_map.hpp) it
// also subscribes PX4's /fmu/out/vehicle_odometry (best effort, as PX4 publishes it) for the pose.

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include "evrace/core/diagnostics.hpp"
#include "evrace/core/participant.hpp"
#include "evrace/core/publisher.hpp"
#include "evrace/core/stats.hpp"
#include "evrace/core/subscriber.hpp"
#include "evrace/msgs/checked_pubsub_type.hpp"
#include "evrace/planner/planner_params.hpp"
#include "evrace/planner/race_planner.hpp"
#include "evrace_msgs/msg/RaceStatusPubSubTypes.h"
#include "evrace_msgs/msg/TargetGatePubSubTypes.h"
#include "px4_msgs/msg/VehicleOdometryPubSubTypes.h"
#include "vision_msgs/msg/Detection2DArrayPubSubTypes.h"

namespace evrace::planner {

struct PlannerNodeCounters {
  uint64_t messages = 0;          // detection messages received
  uint64_t targets_published = 0;
  uint64_t status_published = 0;
  uint64_t publish_failures = 0;
  uint64_t errors = 0;            // messages whose handling threw (logged once)
  uint64_t odometry = 0;          // poses given to the planner (with a gate map)
  uint64_t rejected_odometry = 0;  // not NED, or non-finite
  PlannerCounters planner;
};

class PlannerNode {
 public:
  using DetectionsPubSub = msgs::CheckedPubSubType<vision_msgs::msg::Detection2DArrayPubSubType>;
  using TargetPubSub = evrace_msgs::msg::TargetGatePubSubType;
  using StatusPubSub = evrace_msgs::msg::RaceStatusPubSubType;
  using OdometryPubSub = msgs::CheckedPubSubType<px4_msgs::msg::VehicleOdometryPubSubType>;

  static core::ParticipantOptions default_participant();

  // Throws on bad params (std::invalid_argument), an unreadable gate map (std::runtime_error
  // naming the file) or DDS configuration (core::DdsError). With a gate map, gate_count is the
  // map's number of gates.
  PlannerNode(const PlannerNodeParams& params, core::ParticipantOptions participant = default_participant());
  ~PlannerNode();
  PlannerNode(const PlannerNode&) = delete;
  PlannerNode& operator=(const PlannerNode&) = delete;
  const PlannerNodeParams& params() const { return params_; }

  void start();  // subscribes and starts the status timer
  void stop();   // idempotent

  PlannerNodeCounters counters() const;
  TargetDecision last() const;
  // Detection stamp (the window's last event) -> TargetGate published, system clock.
  core::StatsSnapshot take_latency_window();
  core::StatsSnapshot total_latency() { return total_latency_.take(); }  // over the run (once, at the end)
  int matched_publishers() const { return subscriber_ ? subscriber_->matched() : 0; }
  int matched_subscribers() const { return target_pub_->matched(); }
  const std::string& input_topic() const { return input_topic_; }
  const std::string& target_topic() const { return target_pub_->topic(); }
  const std::string& status_topic() const { return status_pub_->topic(); }

 private:
  PlannerNode(const PlannerNodeParams& params, core::ParticipantOptions participant, GateMap map);
  void on_detections(const vision_msgs::msg::Detection2DArray& msg);
  void on_odometry(const px4_msgs::msg::VehicleOdometry& msg);
  evrace_msgs::msg::RaceStatus make_status_locked(int64_t now_ns);
  void run_status_timer();

  PlannerNodeParams params_;
  std::unique_ptr<core::Participant> participant_;
  std::unique_ptr<core::Publisher<TargetPubSub>> target_pub_;
  std::unique_ptr<core::Publisher<StatusPubSub>> status_pub_;
  std::unique_ptr<core::Subscriber<DetectionsPubSub>> subscriber_;
  std::unique_ptr<core::Subscriber<OdometryPubSub>> odometry_sub_;  // with a gate map only
  std::string input_topic_;

  mutable std::mutex mutex_;  // planner_, started_, counters_, last_status_key_; no DDS call under it
  RacePlanner planner_;
  bool started_ = false;
  int64_t first_window_ns_ = 0;
  uint64_t last_status_key_ = ~uint64_t{0};
  PlannerNodeCounters counters_;
  evrace_msgs::msg::TargetGate target_msg_;
  core::RateLatencyStats latency_;
  core::RateLatencyStats total_latency_;
  core::RateLatencyStats diag_latency_;  // /diagnostics "planner: event_to_target"
  std::unique_ptr<core::DiagnosticsPublisher> diagnostics_;

  std::mutex timer_mutex_;
  std::condition_variable timer_cv_;
  bool stop_ = false;
  std::thread timer_;
};

}  // namespace evrace::planner
