#include "evrace/controller/controller_node.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "evrace/core/clock.hpp"
#include "evrace/core/interfaces.hpp"
#include "evrace/core/logging.hpp"
#include "evrace/core/px4_messages.hpp"
#include "evrace/core/time_msg.hpp"

namespace evrace::controller {

namespace {

namespace px4 = core::px4;
namespace TargetC = evrace_msgs::msg::TargetGate_Constants;

const core::Logger& logger() {
  static const core::Logger log("controller");
  return log;
}

}  // namespace

core::ParticipantOptions ControllerNode::default_participant() {
  core::ParticipantOptions p;
  p.node_name = "controller";
  return p;
}

ControllerNode::ControllerNode(const ControllerNodeParams& params, core::ParticipantOptions participant)
    : params_(params), law_(params.law), link_(params.offboard) {
  if (!(params.rate_hz >= 10 && params.rate_hz <= 1000)) {
    throw std::invalid_argument("controller rate_hz must be 10..1000 (PX4 needs the heartbeat at > 2 Hz)");
  }
  participant_ = std::make_unique<core::Participant>(std::move(participant));
  namespace t = core::topics;
  heartbeat_pub_ = std::make_unique<core::Publisher<px4_msgs::msg::OffboardControlModePubSubType>>(
      *participant_, t::kFmuOffboardControlMode, core::profiles::default_writer);
  setpoint_pub_ = std::make_unique<core::Publisher<px4_msgs::msg::TrajectorySetpointPubSubType>>(
      *participant_, t::kFmuTrajectorySetpoint, core::profiles::default_writer);
  command_pub_ = std::make_unique<core::Publisher<px4_msgs::msg::VehicleCommandPubSubType>>(
      *participant_, t::kFmuVehicleCommand, core::profiles::default_writer);
  cmd_vel_pub_ = std::make_unique<core::Publisher<geometry_msgs::msg::TwistStampedPubSubType>>(
      *participant_, t::kCmdVel, core::profiles::default_writer);
  diagnostics_ = std::make_unique<core::DiagnosticsPublisher>(*participant_, "evrace_controller");
  core::HealthThresholds thresholds;
  thresholds.latency_p99_ms_warn = 20;
  diagnostics_->add("event_to_setpoint", diag_latency_, thresholds);
}

ControllerNode::~ControllerNode() { stop(); }

void ControllerNode::start() {
  if (thread_.joinable() || stop_) return;
  namespace t = core::topics;
  start_ns_ = core::monotonic_ns();
  diagnostics_->start();
  // Every callback catches: nothing may reach the middleware's threads.
  auto guarded = [this](const char* what, auto&& fn) {
    try {
      fn();
    } catch (const std::exception& e) {
      logger().error("{}: {}", what, e.what());
    }
  };
  odometry_sub_ = std::make_unique<core::Subscriber<OdometryPubSub>>(
      *participant_, t::kFmuVehicleOdometry,
      [this, guarded](px4_msgs::msg::VehicleOdometry& msg) {
        guarded("vehicle_odometry", [&] {
          std::lock_guard lock(mutex_);
          px4::VehicleOdometry o;
          if (!px4::from_msg(msg, o)) {
            ++counters_.rejected_odometry;
            return;
          }
          ++counters_.odometry;
          link_.on_odometry(o, static_cast<uint64_t>((core::monotonic_ns() - start_ns_) / 1000));
        });
      },
      core::profiles::sensor_reader);
  vehicle_status_sub_ = std::make_unique<core::Subscriber<VehicleStatusPubSub>>(
      *participant_, t::kFmuVehicleStatus,
      [this, guarded](px4_msgs::msg::VehicleStatus& msg) {
        guarded("vehicle_status", [&] {
          std::lock_guard lock(mutex_);
          ++counters_.status;
          link_.on_status(px4::from_msg(msg));
          have_vehicle_status_ = true;
        });
      },
      core::profiles::sensor_reader);
  ack_sub_ = std::make_unique<core::Subscriber<AckPubSub>>(
      *participant_, t::kFmuVehicleCommandAck,
      [this, guarded](px4_msgs::msg::VehicleCommandAck& msg) {
        guarded("vehicle_command_ack", [&] {
          std::lock_guard lock(mutex_);
          ++counters_.acks;
          if (msg.result() != px4::kResultAccepted) {
            if (counters_.denied_acks++ == 0) {
              logger().warn("PX4 answered command {} with result {}", msg.command(), msg.result());
            }
          }
        });
      },
      core::profiles::sensor_reader);
  race_status_sub_ = std::make_unique<core::Subscriber<StatusPubSub>>(
      *participant_, t::kPlannerStatus,
      [this, guarded](evrace_msgs::msg::RaceStatus& msg) {
        guarded("race_status", [&] {
          std::lock_guard lock(mutex_);
          if (msg.state() == evrace_msgs::msg::RaceStatus_Constants::STATE_FINISHED) race_finished_ = true;
        });
      },
      core::profiles::default_reader);
  // The /planner/target profile requests a deadline (params/qos): a missed one means stale
  // detections, and the law hovers until targets come again.
  core::ReaderHooks hooks;
  hooks.deadline_missed = [this, guarded](std::uint64_t) {
    guarded("target deadline", [&] { on_target_deadline_missed(); });
  };
  target_sub_ = std::make_unique<core::Subscriber<TargetPubSub>>(
      *participant_, t::kTarget,
      [this, guarded](evrace_msgs::msg::TargetGate& msg) { guarded("target", [&] { on_target(msg); }); },
      core::profiles::default_reader, core::QosLookup::topic_then_fallback, std::move(hooks));
  thread_ = std::thread([this] { run(); });
}

void ControllerNode::stop() {
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
  if (diagnostics_) diagnostics_->stop();
  target_sub_.reset();
  race_status_sub_.reset();
  ack_sub_.reset();
  vehicle_status_sub_.reset();
  odometry_sub_.reset();
}

void ControllerNode::on_target_deadline_missed() {
  std::lock_guard lock(mutex_);
  ++counters_.deadline_missed;
  // Only while racing on targets: before take-off the camera sees no motion, so no windows.
  if (!targets_since_deadline_) return;
  targets_since_deadline_ = false;
  logger().warn("no /planner/target within its deadline: detections stale, hover");
  law_.on_detections_lost(core::monotonic_ns());
}

void ControllerNode::on_target(const evrace_msgs::msg::TargetGate& msg) {
  const int64_t stamp = core::from_time_msg(msg.header().stamp());
  const int64_t received = core::now_ns();
  const int64_t now = core::monotonic_ns();
  {
    std::lock_guard lock(mutex_);
    ++counters_.targets;
    targets_since_deadline_ = true;
    input_latency_.record(received - stamp, 1);
    law_.on_detections(now);
    if (msg.state() == TargetC::STATE_PASSED) law_.on_gate_passed(now);
    if (msg.state() == TargetC::STATE_TRACKING || msg.state() == TargetC::STATE_HOLDING) {
      const auto& c = msg.bbox().center().position();
      if (!law_.on_target(now, c.x(), c.y())) ++counters_.rejected_targets;
    }
    // NaN: the planner has no gate map (the paper's reactive search).
    if (!std::isnan(msg.next_gate_bearing()) && !law_.on_search_bearing(now, msg.next_gate_bearing())) {
      ++counters_.rejected_targets;
    }
    if (!std::isnan(msg.next_gate_distance()) && !law_.on_gate_distance(now, msg.next_gate_distance())) {
      ++counters_.rejected_targets;
    }
    target_pending_ = true;
    pending_stamp_ns_ = stamp;
  }
  wake_.notify_all();
}

void ControllerNode::run() {
  const auto period = std::chrono::nanoseconds(static_cast<int64_t>(1e9 / params_.rate_hz));
  auto next = std::chrono::steady_clock::now();
  std::unique_lock lock(mutex_);
  while (!stop_) {
    wake_.wait_until(lock, next, [this] { return stop_ || target_pending_; });
    if (stop_) break;
    const bool scheduled = std::chrono::steady_clock::now() >= next;
    // DDS calls happen without mutex_: a listener holds its reader's lock while it waits for
    // mutex_, so asking a reader (matched()) or a writer under mutex_ would deadlock.
    lock.unlock();
    const bool planner_matched = target_sub_->matched() > 0;
    lock.lock();
    const TickOutputs out = tick(core::monotonic_ns(), planner_matched);
    lock.unlock();
    const bool ok = publish(out);
    const int64_t published_ns = core::now_ns();
    lock.lock();
    if (!ok) ++counters_.publish_failures;
    if (out.target_stamp_ns) {
      const int64_t latency = published_ns - *out.target_stamp_ns;
      latency_.record(latency, 1);
      total_latency_.record(latency, 1);
      diag_latency_.record(latency, 1);
    }
    if (scheduled) {
      next += period;
      const auto now = std::chrono::steady_clock::now();
      if (next < now) next = now + period;  // fell behind (suspended): no burst of ticks
    }
  }
}

ControllerNode::TickOutputs ControllerNode::tick(int64_t now_ns, bool planner_matched) {
  const auto now_us = static_cast<uint64_t>((now_ns - start_ns_) / 1000);
  ++counters_.ticks;
  if (have_vehicle_status_ && link_.phase() == FlightPhase::Idle) link_.start(now_us);

  // The planner's writer gone (process died, link lost): the detector's liveliness is lost.
  if (planner_matched) planner_seen_ = true;
  if (planner_seen_ && !planner_matched) {
    planner_seen_ = false;
    ++counters_.liveliness_lost;
    logger().warn("the planner's /planner/target writer is gone: hover");
    law_.on_detections_lost(now_ns);
  }

  if (link_.phase() == FlightPhase::Racing) {
    setpoint_ = law_.update(now_ns);
    if (setpoint_.mode == Mode::Land) link_.land(now_us);
    if (race_finished_ && params_.land_when_finished) link_.land(now_us);
  }
  TickOutputs t;
  t.link = link_.tick(now_us, setpoint_);
  t.racing = link_.phase() == FlightPhase::Racing;
  t.body = setpoint_;
  counters_.commands_sent += t.link.commands.size();
  if (target_pending_) {
    target_pending_ = false;
    t.target_stamp_ns = pending_stamp_ns_;
  }
  return t;
}

bool ControllerNode::publish(const TickOutputs& t) {
  bool ok = heartbeat_pub_->publish(px4::to_msg(t.link.heartbeat));
  ok = setpoint_pub_->publish(px4::to_msg(t.link.setpoint)) && ok;
  for (const px4::VehicleCommand& c : t.link.commands) ok = command_pub_->publish(px4::to_msg(c)) && ok;
  if (t.racing) {
    geometry_msgs::msg::TwistStamped twist;
    twist.header().stamp(core::to_time_msg(core::now_ns()));
    twist.header().frame_id("base_link");
    twist.twist().linear().x(t.body.vx);
    twist.twist().linear().y(t.body.vy);
    twist.twist().linear().z(t.body.vz);
    twist.twist().angular().z(t.body.yaw_rate);
    ok = cmd_vel_pub_->publish(twist) && ok;
  }
  return ok;
}

ControllerNodeCounters ControllerNode::counters() const {
  std::lock_guard lock(mutex_);
  ControllerNodeCounters c = counters_;
  c.phase = link_.phase();
  c.mode = setpoint_.mode;
  c.law = law_.counters();
  return c;
}

core::StatsSnapshot ControllerNode::take_latency_window() { return latency_.take(); }
core::StatsSnapshot ControllerNode::total_latency() { return total_latency_.take(); }
core::StatsSnapshot ControllerNode::take_input_latency_window() { return input_latency_.take(); }

}  // namespace evrace::controller
