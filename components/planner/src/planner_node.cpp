#include "evrace/planner/planner_node.hpp"

#include <chrono>
#include <cmath>

#include "evrace/core/clock.hpp"
#include "evrace/core/interfaces.hpp"
#include "evrace/core/logging.hpp"
#include "evrace/core/px4_messages.hpp"
#include "evrace/core/time_msg.hpp"
#include "evrace/planner/target_message.hpp"

namespace evrace::planner {

namespace {

const core::Logger& logger() {
  static const core::Logger log("planner");
  return log;
}

// What makes a RaceStatus different from the last one published.
uint64_t status_key(const TargetDecision& d, bool started) {
  return (uint64_t{started} << 63) | (uint64_t{d.finished} << 62) |
         (uint64_t{d.gates_passed} << 32) | (uint64_t{d.lap} << 16) | uint64_t{d.gate_index};
}

// With a gate map, the lap is the map's gates (gate_count follows it).
PlannerNodeParams with_map(PlannerNodeParams params, GateMap& map) {
  if (params.gate_map.empty()) return params;
  map = load_gate_map(params.gate_map);
  if (map.gates.size() != params.planner.gate_count) {
    logger().info("gate_count {} from the gate map {} (params: {})", map.gates.size(), params.gate_map,
                  params.planner.gate_count);
    params.planner.gate_count = static_cast<uint32_t>(map.gates.size());
  }
  return params;
}

}  // namespace

core::ParticipantOptions PlannerNode::default_participant() {
  core::ParticipantOptions p;
  p.node_name = "planner";
  return p;
}

PlannerNode::PlannerNode(const PlannerNodeParams& params, core::ParticipantOptions participant)
    : PlannerNode(params, std::move(participant), GateMap{}) {}

PlannerNode::PlannerNode(const PlannerNodeParams& params, core::ParticipantOptions participant, GateMap map)
    : params_(with_map(params, map)), planner_(params_.planner) {
  if (!map.gates.empty()) planner_.set_map(std::move(map));
  participant_ = std::make_unique<core::Participant>(std::move(participant));
  target_pub_ = std::make_unique<core::Publisher<TargetPubSub>>(*participant_, core::topics::kTarget,
                                                                core::profiles::default_writer);
  status_pub_ = std::make_unique<core::Publisher<StatusPubSub>>(
      *participant_, core::topics::kPlannerStatus, core::profiles::default_writer);
  input_topic_ = participant_->names().resolve(std::string(core::topics::kDetections));
  diagnostics_ = std::make_unique<core::DiagnosticsPublisher>(*participant_, "evrace_planner");
  diagnostics_->add("event_to_target", diag_latency_);
}

PlannerNode::~PlannerNode() { stop(); }

void PlannerNode::start() {
  if (subscriber_ || stop_) return;
  subscriber_ = std::make_unique<core::Subscriber<DetectionsPubSub>>(
      *participant_, core::topics::kDetections,
      [this](vision_msgs::msg::Detection2DArray& msg) {
        try {  // nothing may reach the middleware's thread
          on_detections(msg);
        } catch (const std::exception& e) {
          std::lock_guard lock(mutex_);
          if (counters_.errors++ == 0) logger().error("detections: {}", e.what());
        }
      },
      core::profiles::default_reader);
  if (planner_.has_map()) {
    odometry_sub_ = std::make_unique<core::Subscriber<OdometryPubSub>>(
        *participant_, core::topics::kFmuVehicleOdometry,
        [this](px4_msgs::msg::VehicleOdometry& msg) {
          try {
            on_odometry(msg);
          } catch (const std::exception& e) {
            std::lock_guard lock(mutex_);
            if (counters_.errors++ == 0) logger().error("vehicle_odometry: {}", e.what());
          }
        },
        core::profiles::sensor_reader);
  }
  timer_ = std::thread([this] { run_status_timer(); });
  diagnostics_->start();
}

void PlannerNode::stop() {
  {
    std::lock_guard lock(timer_mutex_);
    stop_ = true;
  }
  timer_cv_.notify_all();
  subscriber_.reset();
  odometry_sub_.reset();
  if (timer_.joinable()) timer_.join();
  if (diagnostics_) diagnostics_->stop();
}

// Messages are made under mutex_ and published after it is released: no DDS call under our lock
// (a listener holds its reader's lock while it waits for mutex_).
void PlannerNode::on_detections(const vision_msgs::msg::Detection2DArray& msg) {
  const std::vector<GateBox> boxes = gate_boxes(msg);
  const int64_t stamp = core::from_time_msg(msg.header().stamp());
  std::optional<evrace_msgs::msg::RaceStatus> status;
  bool has_target = false;
  {
    std::lock_guard lock(mutex_);
    ++counters_.messages;
    if (!started_) {
      started_ = true;
      first_window_ns_ = stamp;
    }
    const TargetDecision d = planner_.on_window(stamp, boxes);
    has_target = d.target.has_value();
    fill_target_gate(d, params_.planner, msg.header(), target_msg_);
    if (status_key(d, started_) != last_status_key_) status = make_status_locked(core::now_ns());
  }
  // target_msg_ is only written on this (the reader's listener) thread.
  const bool sent = target_pub_->publish(target_msg_);
  const int64_t latency = core::now_ns() - stamp;
  const bool status_sent = !status || status_pub_->publish(*status);
  std::lock_guard lock(mutex_);
  if (sent) {
    ++counters_.targets_published;
    latency_.record(latency, has_target ? 1 : 0);
    total_latency_.record(latency, has_target ? 1 : 0);
    diag_latency_.record(latency, has_target ? 1 : 0);
  }
  if (status && status_sent) ++counters_.status_published;
  counters_.publish_failures += (sent ? 0 : 1) + (status_sent ? 0 : 1);
}

void PlannerNode::on_odometry(const px4_msgs::msg::VehicleOdometry& msg) {
  core::px4::VehicleOdometry o;
  const bool ned = core::px4::from_msg(msg, o);
  const MapPose pose{o.position[0], o.position[1], o.position[2], core::px4::yaw_of(o.q)};
  std::lock_guard lock(mutex_);
  if (!ned || o.timestamp_us == 0 || !std::isfinite(pose.north) || !std::isfinite(pose.east) ||
      !std::isfinite(pose.down) || !std::isfinite(pose.yaw)) {
    ++counters_.rejected_odometry;
    return;
  }
  ++counters_.odometry;
  planner_.on_pose(pose);
}

evrace_msgs::msg::RaceStatus PlannerNode::make_status_locked(int64_t now_ns) {
  const TargetDecision& d = planner_.last();
  const double elapsed = started_ ? static_cast<double>(d.t_ns - first_window_ns_) * 1e-9 : 0.0;
  last_status_key_ = status_key(d, started_);
  return race_status(d, params_.planner, started_, now_ns, elapsed);
}

void PlannerNode::run_status_timer() {
  const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(1.0 / params_.status_rate_hz));
  auto next = std::chrono::steady_clock::now();
  std::unique_lock timer_lock(timer_mutex_);
  while (!stop_) {
    evrace_msgs::msg::RaceStatus status;
    {
      std::lock_guard lock(mutex_);
      status = make_status_locked(core::now_ns());
    }
    const bool sent = status_pub_->publish(status);
    {
      std::lock_guard lock(mutex_);
      if (sent) {
        ++counters_.status_published;
      } else {
        ++counters_.publish_failures;
      }
    }
    next += period;
    timer_cv_.wait_until(timer_lock, next, [this] { return stop_; });
  }
}

PlannerNodeCounters PlannerNode::counters() const {
  std::lock_guard lock(mutex_);
  PlannerNodeCounters c = counters_;
  c.planner = planner_.counters();
  return c;
}

TargetDecision PlannerNode::last() const {
  std::lock_guard lock(mutex_);
  return planner_.last();
}

core::StatsSnapshot PlannerNode::take_latency_window() { return latency_.take(); }

}  // namespace evrace::planner
