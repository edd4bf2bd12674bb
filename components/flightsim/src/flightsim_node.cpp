#include "evrace/flightsim/flightsim_node.hpp"

#include <fmt/core.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>
#include <tuple>

#include "event_camera_msgs/msg/EventPacketPubSubTypes.h"
#include "evrace/core/clock.hpp"
#include "evrace/core/interfaces.hpp"
#include "evrace/core/logging.hpp"
#include "evrace/core/publisher.hpp"
#include "evrace/core/px4_messages.hpp"
#include "evrace/core/subscriber.hpp"
#include "evrace/core/time_msg.hpp"
#include "evrace/driver/packet_message.hpp"
#include "evrace/driver/packetizer.hpp"
#include "evrace/events/codec.hpp"
#include "evrace/flightsim/flight_camera.hpp"
#include "evrace/flightsim/multicopter.hpp"
#include "evrace/flightsim/race_video.hpp"
#include "evrace/msgs/checked_pubsub_type.hpp"
#include "evrace_msgs/msg/RaceStatusPubSubTypes.h"
#include "evrace_msgs/msg/TargetGatePubSubTypes.h"
#include "nav_msgs/msg/OdometryPubSubTypes.h"
#include "vision_msgs/msg/Detection2DArrayPubSubTypes.h"
#include "px4_msgs/msg/OffboardControlModePubSubTypes.h"
#include "px4_msgs/msg/TrajectorySetpointPubSubTypes.h"
#include "px4_msgs/msg/VehicleCommandAckPubSubTypes.h"
#include "px4_msgs/msg/VehicleCommandPubSubTypes.h"
#include "px4_msgs/msg/VehicleOdometryPubSubTypes.h"
#include "px4_msgs/msg/VehicleStatusPubSubTypes.h"

namespace evrace::flightsim {

namespace px4 = core::px4;

namespace {

sim::SimConfig camera_config(const FlightsimParams& p) {
  sim::SimConfig c = flight_camera_config(p.light, p.threshold);
  c.sampling.min_rate_hz = p.camera_min_rate_hz;
  c.sampling.max_rate_hz = std::max(c.sampling.max_rate_hz, p.camera_min_rate_hz);
  return c;
}


using OffboardSub = core::Subscriber<msgs::CheckedPubSubType<px4_msgs::msg::OffboardControlModePubSubType>>;
using SetpointSub = core::Subscriber<msgs::CheckedPubSubType<px4_msgs::msg::TrajectorySetpointPubSubType>>;
using CommandSub = core::Subscriber<msgs::CheckedPubSubType<px4_msgs::msg::VehicleCommandPubSubType>>;
using TargetSub = core::Subscriber<msgs::CheckedPubSubType<evrace_msgs::msg::TargetGatePubSubType>>;
using DetectionsSub = core::Subscriber<msgs::CheckedPubSubType<vision_msgs::msg::Detection2DArrayPubSubType>>;
using VehicleOdometryPub = core::Publisher<px4_msgs::msg::VehicleOdometryPubSubType>;
using VehicleStatusPub = core::Publisher<px4_msgs::msg::VehicleStatusPubSubType>;
using AckPub = core::Publisher<px4_msgs::msg::VehicleCommandAckPubSubType>;
using SimOdometryPub = core::Publisher<nav_msgs::msg::OdometryPubSubType>;
using RaceStatusPub = core::Publisher<evrace_msgs::msg::RaceStatusPubSubType>;
using EventsPub = core::Publisher<event_camera_msgs::msg::EventPacketPubSubType>;
using TruthPub = core::Publisher<vision_msgs::msg::Detection2DArrayPubSubType>;

namespace rs = evrace_msgs::msg::RaceStatus_Constants;

constexpr size_t kMaxPendingAcks = 256;

const core::Logger& logger() {
  static const core::Logger log("flightsim");
  return log;
}

int64_t to_ns(double s) { return static_cast<int64_t>(std::llround(s * 1e9)); }

void check_params(const FlightsimParams& p) {
  auto bad = [](const char* name, double v) {
    throw std::invalid_argument(fmt::format("flightsim {} = {} is out of range", name, v));
  };
  if (p.laps < 1) bad("laps", p.laps);
  if (!(p.physics_dt_s > 0 && p.physics_dt_s <= 0.02)) bad("physics_dt_s", p.physics_dt_s);
  if (!(p.odometry_rate_hz > 0)) bad("odometry_rate_hz", p.odometry_rate_hz);
  if (!(p.status_rate_hz > 0)) bad("status_rate_hz", p.status_rate_hz);
  if (!(p.race_status_rate_hz > 0)) bad("race_status_rate_hz", p.race_status_rate_hz);
  if (!(p.packet_period_ms > 0)) bad("packet_period_ms", p.packet_period_ms);
  if (!(p.time_limit_s > 0)) bad("time_limit_s", p.time_limit_s);
  if (!(p.linger_s >= 0)) bad("linger_s", p.linger_s);
}

driver::PacketizerConfig packetizer_config(const FlightsimParams& p) {
  driver::PacketizerConfig c;
  c.period_ns = std::max<int64_t>(1, to_ns(p.packet_period_ms * 1e-3));
  c.events_per_packet = 0;
  const std::optional<events::Encoding> e = events::parse_encoding(p.encoding);
  if (!e) throw std::invalid_argument(fmt::format("flightsim encoding '{}' is not known", p.encoding));
  c.encoding = *e;
  return c;
}

MulticopterState start_state(const Track& track) {
  MulticopterState s;
  s.position = track.start;
  s.yaw = track.start_yaw;
  return s;
}

RefereeParams referee_params(int laps) {
  RefereeParams r;
  r.laps = laps;
  return r;
}

// Next time a periodic message is due: one period on, or one period from now when it fell behind.
bool due(int64_t now_ns, int64_t& next_ns, int64_t period_ns) {
  if (now_ns < next_ns) return false;
  next_ns += period_ns;
  if (next_ns <= now_ns) next_ns = now_ns + period_ns;
  return true;
}

}  // namespace

std::string_view flightsim_end_name(FlightsimEnd end) {
  switch (end) {
    case FlightsimEnd::Running: return "running";
    case FlightsimEnd::Finished: return "finished";
    case FlightsimEnd::Crashed: return "crashed";
    case FlightsimEnd::Timeout: return "timeout";
    case FlightsimEnd::Landed: return "landed";
    case FlightsimEnd::Stopped: return "stopped";
  }
  return "?";
}

struct FlightsimNode::Impl {
  Impl(const FlightsimParams& p, const Track& track)
      : dt_s(p.physics_dt_s),
        dt_ns(std::max<int64_t>(1, to_ns(p.physics_dt_s))),
        copter(p.vehicle, start_state(track)),
        referee(track, referee_params(p.laps)),
        camera(track, camera_config(p)),
        packetizer(packetizer_config(p)),
        px4(p.px4) {
    meta.frame_id = p.frame_id;
    meta.encoding = p.encoding;
    meta.resolution = camera.resolution();
    lookahead_ns = camera.lookahead_ns();
    odometry_period_ns = std::max<int64_t>(1, to_ns(1.0 / p.odometry_rate_hz));
    truth_period_ns = p.truth_rate_hz > 0 ? std::max<int64_t>(1, to_ns(1.0 / p.truth_rate_hz)) : 0;
    status_period_ns = std::max<int64_t>(1, to_ns(1.0 / p.status_rate_hz));
    race_status_period_ns = std::max<int64_t>(1, to_ns(1.0 / p.race_status_rate_hz));
    path_period_ns = to_ns(1.0 / kPathSampleHz);
    limit_ns = to_ns(p.time_limit_s);
    linger_ns = to_ns(p.linger_s);
    laps = p.laps;
    time_limit_s = p.time_limit_s;
    camera.add_pose(0.0, copter.pose());
  }

  // PX4's clock: microseconds on the steady clock since start(). Read under px4_mutex, so a
  // message's stamp and the emulator's update() never go backwards against each other.
  uint64_t px4_now_us() const {
    const auto d = std::chrono::steady_clock::now() - start_steady;
    return static_cast<uint64_t>(std::max<int64_t>(
        0, std::chrono::duration_cast<std::chrono::microseconds>(d).count()));
  }

  // Listener side: only hands the message to the emulator (and queues the ack).
  bool accept_sample() {
    if (started.load(std::memory_order_acquire)) return true;
    samples_before_start.fetch_add(1, std::memory_order_relaxed);
    return false;
  }
  void on_offboard(const px4_msgs::msg::OffboardControlMode& m) {
    if (!accept_sample()) return;
    try {
      std::lock_guard lock(px4_mutex);
      px4.on_offboard_control_mode(px4::from_msg(m), px4_now_us());
    } catch (...) {
      listener_errors.fetch_add(1, std::memory_order_relaxed);
    }
  }
  void on_setpoint(const px4_msgs::msg::TrajectorySetpoint& m) {
    if (!accept_sample()) return;
    try {
      std::lock_guard lock(px4_mutex);
      px4.on_trajectory_setpoint(px4::from_msg(m), px4_now_us());
    } catch (...) {
      listener_errors.fetch_add(1, std::memory_order_relaxed);
    }
  }
  void on_command(const px4_msgs::msg::VehicleCommand& m) {
    if (!accept_sample()) return;
    try {
      std::lock_guard lock(px4_mutex);
      const px4::VehicleCommandAck ack = px4.on_vehicle_command(px4::from_msg(m), px4_now_us(), on_ground);
      if (pending_acks.size() < kMaxPendingAcks) {
        pending_acks.push_back(ack);
      } else {
        ++acks_dropped;
      }
    } catch (...) {
      listener_errors.fetch_add(1, std::memory_order_relaxed);
    }
  }

  // Worker side.
  void step();
  void run_camera();
  void publish_due(int64_t start_ns);
  void publish_truth(int64_t start_ns);
  void publish_race_status(int64_t start_ns, bool force);
  // The end the state now calls for, or Running.
  FlightsimEnd end_now(std::string& reason) const;
  void snapshot(FlightsimEnd end);

  // Configuration.
  double dt_s;
  int64_t dt_ns;
  int64_t lookahead_ns = 0;
  int64_t odometry_period_ns = 0, status_period_ns = 0, race_status_period_ns = 0;
  int64_t truth_period_ns = 0, next_truth_ns = 0;  // 0: no /flightsim/gate_truth
  std::vector<events::Box> latest_truth;           // the last label tick's boxes
  uint64_t latest_truth_us = 0;
  int64_t path_period_ns = 0, limit_ns = 0, linger_ns = 0;
  int laps = 1;
  double time_limit_s = 0;

  // Simulation: the worker only.
  Multicopter copter;
  Referee referee;
  FlightCamera camera;
  driver::Packetizer packetizer;
  driver::PacketMeta meta;
  int64_t sim_ns = 0;
  int64_t camera_ns = 0;
  int64_t next_odometry_ns = 0, next_status_ns = 0, next_race_status_ns = 0, next_path_ns = 0;
  bool armed = false;          // the emulator's, as of the last step
  uint8_t nav_state = px4::kNavStatePosctl;
  bool has_flown = false;      // left the floor armed, ever
  bool flying_armed = false;   // left the floor since the last arming (the referee's "racing")
  std::optional<double> takeoff_s;
  std::optional<px4::VehicleStatus> last_status;
  std::optional<std::tuple<uint8_t, uint32_t, uint32_t, std::string>> last_race_status;
  FlightsimEnd end = FlightsimEnd::Running;
  std::string end_reason;
  double end_time_s = 0;
  double wall_s = 0;
  FlightsimCounters counters;  // the worker's part
  std::vector<events::Event> events;
  std::vector<events::Box> truth;
  std::vector<driver::Packet> packets;
  std::vector<px4::VehicleCommandAck> acks_out;
  event_camera_msgs::msg::EventPacket event_msg;

  // Shared with the listeners (px4_mutex).
  std::mutex px4_mutex;
  Px4Emulator px4;
  bool on_ground = true;
  std::vector<px4::VehicleCommandAck> pending_acks;
  uint64_t acks_dropped = 0;
  std::chrono::steady_clock::time_point start_steady;
  std::atomic<bool> started{false};
  std::atomic<uint64_t> samples_before_start{0};
  std::atomic<uint64_t> listener_errors{0};

  // Shared with callers (state_mutex).
  mutable std::mutex state_mutex;
  FlightsimStatus status;
  std::vector<FlightsimPathSample> path;

  // Endpoints, declared last: destroyed first (the listeners use the members above).
  std::unique_ptr<VehicleOdometryPub> odometry_pub;
  std::unique_ptr<VehicleStatusPub> status_pub;
  std::unique_ptr<AckPub> ack_pub;
  std::unique_ptr<SimOdometryPub> sim_odometry_pub;
  std::unique_ptr<RaceStatusPub> race_status_pub;
  std::unique_ptr<EventsPub> events_pub;
  std::unique_ptr<TruthPub> truth_pub;  // null when truth_rate_hz is 0
  std::unique_ptr<OffboardSub> offboard_sub;
  std::unique_ptr<SetpointSub> setpoint_sub;
  std::unique_ptr<CommandSub> command_sub;
  std::unique_ptr<TargetSub> target_sub;  // the planner's state, for the picture and the video
  std::unique_ptr<DetectionsSub> detections_sub;  // the detector's boxes, for the video only
  std::unique_ptr<RaceVideo> video;
  std::atomic<uint8_t> target_state{0};
};

void FlightsimNode::Impl::step() {
  VelocityCommand cmd;
  {
    std::lock_guard lock(px4_mutex);
    cmd = px4.update(px4_now_us(), copter.state());
    on_ground = copter.state().on_ground;
    armed = px4.armed();
    nav_state = px4.nav_state();
  }
  const Eigen::Vector3d before = copter.state().position;
  copter.step(dt_s, cmd);
  sim_ns += dt_ns;
  ++counters.steps;
  const double t = static_cast<double>(sim_ns) * 1e-9;
  camera.add_pose(t, copter.pose());
  if (!armed) flying_armed = false;
  if (armed && !copter.state().on_ground) {
    if (!takeoff_s) takeoff_s = t;
    has_flown = true;
    flying_armed = true;
  }
  // The floor is allowed while landing and before take-off (as the lockstep race's phases).
  const bool racing = flying_armed && nav_state != px4::kNavStateAutoLand;
  referee.update(t, before, copter.state().position, racing);
}

void FlightsimNode::Impl::run_camera() {
  if (sim_ns - lookahead_ns <= camera_ns) return;
  camera_ns = sim_ns - lookahead_ns;
  events.clear();
  truth.clear();
  camera.run_until(camera_ns, events, truth);
  counters.events += events.size();
  if (video) video->add(events, truth, camera_ns);
  if (!truth.empty()) {  // keep the newest tick's boxes (ticks without a visible gate add none)
    latest_truth_us = truth.back().t_us;
    latest_truth.clear();
    for (const events::Box& b : truth) {
      if (b.t_us == latest_truth_us) latest_truth.push_back(b);
    }
  }
  packets.clear();
  packetizer.push(events, packets);  // published by publish_due()
}

FlightsimEnd FlightsimNode::Impl::end_now(std::string& reason) const {
  switch (referee.outcome()) {
    case RaceOutcome::Finished:
      reason.clear();
      return FlightsimEnd::Finished;
    case RaceOutcome::Crashed:
      reason = referee.crash_reason();
      return FlightsimEnd::Crashed;
    case RaceOutcome::Flying:
      break;
  }
  if (has_flown && !armed && copter.state().on_ground) {
    reason = fmt::format("landed and disarmed after {} of {} gates", referee.gates_in_order(),
                         referee.gate_count() * laps);
    return FlightsimEnd::Landed;
  }
  if (sim_ns >= limit_ns) {
    reason = fmt::format("time limit {} s", time_limit_s);
    return FlightsimEnd::Timeout;
  }
  return FlightsimEnd::Running;
}

void FlightsimNode::Impl::publish_race_status(int64_t start_ns, bool force) {
  evrace_msgs::msg::RaceStatus m;
  m.header().stamp(core::to_time_msg(start_ns + sim_ns));
  m.header().frame_id("map");
  const uint32_t gate_count = static_cast<uint32_t>(referee.gate_count());
  uint8_t state = rs::STATE_RACING;
  std::string message;
  switch (end) {
    case FlightsimEnd::Finished:
      state = rs::STATE_FINISHED;
      break;
    case FlightsimEnd::Running:
      if (!armed && !has_flown) {
        state = rs::STATE_IDLE;
      } else if (!flying_armed && armed) {
        state = rs::STATE_ARMING;  // armed, still on the floor
      } else if (nav_state == px4::kNavStateAutoLand) {
        state = rs::STATE_LANDING;
      }
      break;
    default:
      state = rs::STATE_ABORTED;
      message = end_reason;
  }
  uint32_t gate_index = static_cast<uint32_t>(referee.next_gate());
  uint32_t lap = static_cast<uint32_t>(referee.laps_done());
  if (referee.outcome() == RaceOutcome::Finished) {
    gate_index = gate_count;
    lap = static_cast<uint32_t>(laps - 1);
  }
  double elapsed = 0;
  if (takeoff_s) {
    const double now_s = end == FlightsimEnd::Running ? static_cast<double>(sim_ns) * 1e-9 : end_time_s;
    elapsed = std::max(0.0, now_s - *takeoff_s);
  }
  auto key = std::make_tuple(state, gate_index, lap, message);
  const bool changed = !last_race_status || *last_race_status != key;
  const bool periodic = due(sim_ns, next_race_status_ns, race_status_period_ns);
  if (!changed && !periodic && !force) return;
  last_race_status = std::move(key);
  m.state(state);
  m.gate_index(gate_index);
  m.gate_count(gate_count);
  m.lap(lap);
  m.lap_count(static_cast<uint32_t>(laps));
  m.elapsed_s(elapsed);
  m.message(message);
  if (race_status_pub->publish(m)) {
    ++counters.race_status;
  } else {
    ++counters.publish_failures;
  }
}

// The oracle over DDS: the boxes of the newest label tick within one period (none: an empty
// array, so a planner sees that no gate is in view), stamped with the camera's time.
void FlightsimNode::Impl::publish_truth(int64_t start_ns) {
  vision_msgs::msg::Detection2DArray m;
  m.header().stamp(core::to_time_msg(start_ns + camera_ns));
  m.header().frame_id(meta.frame_id);
  const bool fresh = camera_ns - static_cast<int64_t>(latest_truth_us) * 1000 <= truth_period_ns;
  if (fresh) {
    for (const events::Box& b : latest_truth) {
      vision_msgs::msg::Detection2D d;
      d.header(m.header());
      d.bbox().center().position().x(static_cast<double>(b.x) + 0.5 * static_cast<double>(b.w));
      d.bbox().center().position().y(static_cast<double>(b.y) + 0.5 * static_cast<double>(b.h));
      d.bbox().size_x(b.w);
      d.bbox().size_y(b.h);
      d.id(std::to_string(b.track_id));  // the gate's index in the track
      vision_msgs::msg::ObjectHypothesisWithPose h;
      h.hypothesis().class_id("gate");
      h.hypothesis().score(1.0);
      d.results().push_back(h);
      m.detections().push_back(d);
    }
  }
  if (truth_pub->publish(m)) {
    ++counters.truth;
  } else {
    ++counters.publish_failures;
  }
}

void FlightsimNode::Impl::publish_due(int64_t start_ns) {
  // Events: packets complete up to the camera's time, stamped with their first event's time.
  for (driver::Packet& p : packets) {
    const uint64_t n = p.event_count;
    driver::fill_message(p, start_ns + p.first_t_ns, meta, event_msg);
    if (events_pub->publish(event_msg)) {
      ++counters.packets;
      counters.packet_events += n;
    } else {
      ++counters.publish_failures;
    }
  }
  packets.clear();

  px4::VehicleStatus st;
  uint64_t now_us = 0;
  acks_out.clear();
  {
    std::lock_guard lock(px4_mutex);
    now_us = px4_now_us();
    st = px4.status(now_us);
    acks_out.swap(pending_acks);
  }
  for (const px4::VehicleCommandAck& a : acks_out) {
    if (ack_pub->publish(px4::to_msg(a))) {
      ++counters.acks;
    } else {
      ++counters.publish_failures;
    }
  }
  const bool status_changed = !last_status || last_status->nav_state != st.nav_state ||
                              last_status->arming_state != st.arming_state;
  if (due(sim_ns, next_status_ns, status_period_ns) || status_changed) {
    last_status = st;
    if (status_pub->publish(px4::to_msg(st))) {
      ++counters.vehicle_status;
    } else {
      ++counters.publish_failures;
    }
  }

  if (due(sim_ns, next_odometry_ns, odometry_period_ns)) {
    const MulticopterState& s = copter.state();
    const sim::Pose pose = copter.pose();
    const bool ok = odometry_pub->publish(px4::to_msg(odometry_message(s, pose, now_us)));
    nav_msgs::msg::Odometry o;
    o.header().stamp(core::to_time_msg(start_ns + sim_ns));
    o.header().frame_id("map");
    o.child_frame_id("base_link");
    geometry_msgs::msg::Pose& p = o.pose().pose();
    p.position().x(s.position.x());
    p.position().y(s.position.y());
    p.position().z(s.position.z());
    const Eigen::Quaterniond q(pose.rotation);
    p.orientation().x(q.x());
    p.orientation().y(q.y());
    p.orientation().z(q.z());
    p.orientation().w(q.w());
    // nav_msgs convention: the twist in the child frame (body FLU).
    const Eigen::Vector3d v = pose.rotation.transpose() * s.velocity;
    const Eigen::Vector3d w = pose.rotation.transpose() * Eigen::Vector3d(0, 0, s.yaw_rate);
    geometry_msgs::msg::Twist& tw = o.twist().twist();
    tw.linear().x(v.x());
    tw.linear().y(v.y());
    tw.linear().z(v.z());
    tw.angular().x(w.x());
    tw.angular().y(w.y());
    tw.angular().z(w.z());
    const bool ok2 = sim_odometry_pub->publish(o);
    if (ok && ok2) {
      ++counters.odometry;
    } else {
      ++counters.publish_failures;
    }
  }

  if (truth_pub && due(sim_ns, next_truth_ns, truth_period_ns)) publish_truth(start_ns);

  publish_race_status(start_ns, false);

  if (due(sim_ns, next_path_ns, path_period_ns)) {
    const MulticopterState& s = copter.state();
    FlightsimPathSample sample{static_cast<double>(sim_ns) * 1e-9, s.position, s.yaw, s.velocity.norm(),
                               target_state.load()};
    std::lock_guard lock(state_mutex);
    path.push_back(sample);
  }
}

void FlightsimNode::Impl::snapshot(FlightsimEnd node_end) {
  FlightsimCounters c = counters;
  c.samples_before_start = samples_before_start.load(std::memory_order_relaxed);
  c.listener_errors = listener_errors.load(std::memory_order_relaxed);
  {
    std::lock_guard lock(px4_mutex);
    c.px4 = px4.counters();
    c.acks_dropped = acks_dropped;
  }
  const MulticopterState& s = copter.state();
  std::lock_guard lock(state_mutex);
  status.sim_time_s = static_cast<double>(sim_ns) * 1e-9;
  status.nav_state = nav_state;
  status.armed = armed;
  status.on_ground = s.on_ground;
  status.position = s.position;
  status.speed = s.velocity.norm();
  status.gates_in_order = referee.gates_in_order();
  status.gates_total = referee.gate_count() * laps;
  status.next_gate = referee.next_gate();
  status.laps_done = referee.laps_done();
  status.end = node_end;
  status.counters = c;
}

FlightsimNode::FlightsimNode(const FlightsimParams& params, FlightsimNodeOptions options)
    : params_(params) {
  check_params(params_);
  track_ = track_by_name(params_.track);
  participant_ = std::make_unique<core::Participant>(options.participant);
  impl_ = std::make_unique<Impl>(params_, track_);
  Impl& m = *impl_;
  core::Participant& p = *participant_;
  const auto lookup = options.lookup;
  namespace t = core::topics;
  m.odometry_pub = std::make_unique<VehicleOdometryPub>(p, t::kFmuVehicleOdometry, core::profiles::sensor_writer, lookup);
  m.status_pub = std::make_unique<VehicleStatusPub>(p, t::kFmuVehicleStatus, core::profiles::sensor_writer, lookup);
  m.ack_pub = std::make_unique<AckPub>(p, t::kFmuVehicleCommandAck, core::profiles::sensor_writer, lookup);
  m.sim_odometry_pub = std::make_unique<SimOdometryPub>(p, t::kSimOdometry, core::profiles::sensor_writer, lookup);
  m.race_status_pub = std::make_unique<RaceStatusPub>(p, t::kSimRaceStatus, core::profiles::default_writer, lookup);
  m.events_pub = std::make_unique<EventsPub>(p, t::kEvents, core::profiles::sensor_writer, lookup);
  if (params.truth_rate_hz > 0) {
    m.truth_pub = std::make_unique<TruthPub>(p, t::kSimGateTruth, core::profiles::default_writer, lookup);
  }
  m.offboard_sub = std::make_unique<OffboardSub>(
      p, t::kFmuOffboardControlMode,
      [&m](px4_msgs::msg::OffboardControlMode& msg) { m.on_offboard(msg); },
      core::profiles::sensor_reader, lookup);
  m.setpoint_sub = std::make_unique<SetpointSub>(
      p, t::kFmuTrajectorySetpoint,
      [&m](px4_msgs::msg::TrajectorySetpoint& msg) { m.on_setpoint(msg); },
      core::profiles::sensor_reader, lookup);
  m.command_sub = std::make_unique<CommandSub>(
      p, t::kFmuVehicleCommand, [&m](px4_msgs::msg::VehicleCommand& msg) { m.on_command(msg); },
      core::profiles::sensor_reader, lookup);
  if (!options.video.empty()) m.video = std::make_unique<RaceVideo>(options.video, m.camera.resolution());
  m.target_sub = std::make_unique<TargetSub>(
      p, t::kTarget,
      [&m](evrace_msgs::msg::TargetGate& msg) {
        m.target_state.store(msg.state());
        if (!m.video) return;
        namespace C = evrace_msgs::msg::TargetGate_Constants;
        const bool held = msg.state() == C::STATE_HOLDING;
        if (msg.state() == C::STATE_TRACKING || held) {
          const auto& b = msg.bbox();
          m.video->set_target(VideoBox{static_cast<float>(b.center().position().x() - 0.5 * b.size_x()),
                                       static_cast<float>(b.center().position().y() - 0.5 * b.size_y()),
                                       static_cast<float>(b.size_x()), static_cast<float>(b.size_y())},
                              held);
        } else {
          m.video->set_target(std::nullopt, false);
        }
      },
      core::profiles::default_reader, lookup);
  if (m.video) {
    m.detections_sub = std::make_unique<DetectionsSub>(
        p, t::kDetections,
        [&m](vision_msgs::msg::Detection2DArray& msg) {
          std::vector<VideoBox> boxes;
          for (const auto& d : msg.detections()) {
            const auto& b = d.bbox();
            boxes.push_back({static_cast<float>(b.center().position().x() - 0.5 * b.size_x()),
                             static_cast<float>(b.center().position().y() - 0.5 * b.size_y()),
                             static_cast<float>(b.size_x()), static_cast<float>(b.size_y()),
                             d.results().empty() ? -1.0F : static_cast<float>(d.results()[0].hypothesis().score())});
          }
          m.video->set_detections(std::move(boxes));
        },
        core::profiles::default_reader, lookup);
  }
  m.snapshot(FlightsimEnd::Running);
}

FlightsimNode::~FlightsimNode() {
  stop();
  impl_.reset();  // endpoints before the participant
  participant_.reset();
}

void FlightsimNode::start() {
  if (started_.exchange(true)) return;
  Impl& m = *impl_;
  {
    std::lock_guard lock(m.px4_mutex);
    m.start_steady = std::chrono::steady_clock::now();
    start_ns_.store(core::now_ns());
  }
  m.started.store(true, std::memory_order_release);
  worker_ = std::thread([this] { run(); });
}

void FlightsimNode::stop() {
  stop_.store(true);
  if (worker_.joinable()) worker_.join();
  if (!started_.load() && !finished_.load()) {
    // Never started: the result is an empty stopped run.
    Impl& m = *impl_;
    m.end = FlightsimEnd::Stopped;
    m.end_reason = "stopped before start";
    m.snapshot(m.end);
    std::lock_guard lock(finished_mutex_);
    finished_.store(true);
    finished_cv_.notify_all();
  }
}

bool FlightsimNode::wait_finished(std::chrono::milliseconds timeout) const {
  std::unique_lock lock(finished_mutex_);
  return finished_cv_.wait_for(lock, timeout, [this] { return finished_.load(); });
}

std::exception_ptr FlightsimNode::error() const {
  std::lock_guard lock(error_mutex_);
  return error_;
}

void FlightsimNode::run() {
  Impl& m = *impl_;
  const auto start_steady = m.start_steady;
  const int64_t start_ns = start_ns_.load();
  const int64_t max_catch_up = std::max<int64_t>(1, to_ns(kMaxCatchUpS) / m.dt_ns);
  int64_t slip_ns = 0;
  try {
    while (!stop_.load()) {
      std::this_thread::sleep_until(start_steady + std::chrono::nanoseconds(slip_ns + m.sim_ns + m.dt_ns));
      if (stop_.load()) break;
      const int64_t elapsed_ns =
          std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - start_steady)
              .count() - slip_ns;
      int64_t steps = std::max<int64_t>(1, (elapsed_ns - m.sim_ns) / m.dt_ns);
      if (steps > max_catch_up) {
        const int64_t given_up = (steps - max_catch_up) * m.dt_ns;
        slip_ns += given_up;
        ++m.counters.clock_slips;
        m.counters.slipped_s += static_cast<double>(given_up) * 1e-9;
        steps = max_catch_up;
      }
      m.counters.overruns += static_cast<uint64_t>(steps - 1);
      for (int64_t k = 0; k < steps; ++k) {
        m.step();
        if (m.end == FlightsimEnd::Running) {
          const FlightsimEnd e = m.end_now(m.end_reason);
          if (e != FlightsimEnd::Running) {
            m.end = e;
            m.end_time_s = static_cast<double>(m.sim_ns) * 1e-9;
            ended_.store(true);
            logger().info("race {} at {:.2f} s{}", flightsim_end_name(e), m.end_time_s,
                          m.end_reason.empty() ? std::string() : ": " + m.end_reason);
          }
        }
      }
      m.run_camera();
      // Stamps are the wall time at which the world shows that sim instant: after a slip the
      // world resumed slip_ns later, so without it every later stamp would look slip_ns old
      // (a run measured event -> setpoint at 105 ms for one 86 ms slip).
      m.publish_due(start_ns + slip_ns);
      m.snapshot(m.end);
      if (m.end != FlightsimEnd::Running &&
          m.sim_ns >= to_ns(m.end_time_s) + m.linger_ns) {
        break;
      }
    }
  } catch (const std::exception& e) {
    logger().error("worker failed: {}", e.what());
    std::lock_guard lock(error_mutex_);
    error_ = std::current_exception();
  } catch (...) {
    logger().error("worker failed");
    std::lock_guard lock(error_mutex_);
    error_ = std::current_exception();
  }
  if (m.end == FlightsimEnd::Running) {
    m.end = FlightsimEnd::Stopped;
    m.end_reason = error() ? "the simulator failed" : "stopped";
    m.end_time_s = static_cast<double>(m.sim_ns) * 1e-9;
    ended_.store(true);
    try {
      m.publish_race_status(start_ns + slip_ns, true);  // ABORTED, for whoever listens
    } catch (...) {
    }
  }
  m.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_steady).count();
  if (m.video) {
    try {
      m.video->close();
      m.counters.video_frames = m.video->frames();
      m.counters.video_dropped = m.video->dropped_frames();
    } catch (const std::exception& e) {
      logger().error("video {}: {}", m.video->path().string(), e.what());
    }
  }
  m.snapshot(m.end);
  {
    std::lock_guard lock(finished_mutex_);
    finished_.store(true);
  }
  finished_cv_.notify_all();
}

FlightsimStatus FlightsimNode::status() const {
  std::lock_guard lock(impl_->state_mutex);
  return impl_->status;
}

FlightsimResult FlightsimNode::result() const {
  const Impl& m = *impl_;
  FlightsimResult r;
  r.track = track_.name;
  const FlightsimStatus s = status();
  r.counters = s.counters;
  r.sim_time_s = s.sim_time_s;
  r.gates_in_order = s.gates_in_order;
  r.gates_total = s.gates_total;
  r.laps_done = s.laps_done;
  r.end = s.end;
  {
    std::lock_guard lock(m.state_mutex);
    r.path = m.path;
  }
  if (finished()) {  // the worker's state is settled: read it directly
    r.end = m.end;
    r.reason = m.end_reason;
    r.end_time_s = m.end_time_s;
    r.takeoff_s = m.takeoff_s;
    r.crossings = m.referee.crossings();
    if (m.referee.finish_time_s() && m.takeoff_s) {
      r.race_time_s = *m.referee.finish_time_s() - *m.takeoff_s;
    }
    r.wall_s = m.wall_s;
  }
  return r;
}

events::Resolution FlightsimNode::resolution() const { return impl_->camera.resolution(); }

std::vector<FlightsimEndpoint> FlightsimNode::subscriptions() const {
  const Impl& m = *impl_;
  return {{m.offboard_sub->topic(), "px4_msgs/msg/OffboardControlMode", m.offboard_sub->profile()},
          {m.setpoint_sub->topic(), "px4_msgs/msg/TrajectorySetpoint", m.setpoint_sub->profile()},
          {m.command_sub->topic(), "px4_msgs/msg/VehicleCommand", m.command_sub->profile()},
          {m.target_sub->topic(), "evrace_msgs/msg/TargetGate (the picture's colours)", m.target_sub->profile()}};
}

std::vector<FlightsimEndpoint> FlightsimNode::publications() const {
  const Impl& m = *impl_;
  std::vector<FlightsimEndpoint> out = {{m.odometry_pub->topic(), "px4_msgs/msg/VehicleOdometry", m.odometry_pub->profile()},
          {m.status_pub->topic(), "px4_msgs/msg/VehicleStatus", m.status_pub->profile()},
          {m.ack_pub->topic(), "px4_msgs/msg/VehicleCommandAck", m.ack_pub->profile()},
          {m.sim_odometry_pub->topic(), "nav_msgs/msg/Odometry", m.sim_odometry_pub->profile()},
          {m.race_status_pub->topic(), "evrace_msgs/msg/RaceStatus", m.race_status_pub->profile()},
          {m.events_pub->topic(), "event_camera_msgs/msg/EventPacket", m.events_pub->profile()}};
  if (m.truth_pub) out.push_back({m.truth_pub->topic(), "vision_msgs/msg/Detection2DArray (truth)", m.truth_pub->profile()});
  return out;
}

}  // namespace evrace::flightsim
