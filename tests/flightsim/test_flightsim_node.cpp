// FlightsimNode over DDS, with a test participant playing the controller (PX4 offboard over
// /fmu/in/*, reading /fmu/out/*, /flightsim/* and the event camera): the offboard rules as PX4
// applies them, the vehicle flying a NED setpoint (ENU truth), event packets, the failsafe on
// heartbeat loss, bad setpoints, and the ends of a race (crash, finish). Its parameters: the
// shipped params/flightsim.yaml and the README's table are the table's, bad values name the key.
#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "event_camera_msgs/msg/EventPacketPubSubTypes.h"
#include "evrace/core/clock.hpp"
#include "evrace/core/interfaces.hpp"
#include "evrace/core/param_table.hpp"
#include "evrace/core/params.hpp"
#include "evrace/core/publisher.hpp"
#include "evrace/core/px4_messages.hpp"
#include "evrace/core/subscriber.hpp"
#include "evrace/core/time_msg.hpp"
#include "evrace/flightsim/flightsim_node.hpp"
#include "evrace/flightsim/flightsim_params.hpp"
#include "evrace_msgs/msg/RaceStatusPubSubTypes.h"
#include "nav_msgs/msg/OdometryPubSubTypes.h"
#include "px4_msgs/msg/OffboardControlModePubSubTypes.h"
#include "px4_msgs/msg/TrajectorySetpointPubSubTypes.h"
#include "px4_msgs/msg/VehicleCommandAckPubSubTypes.h"
#include "px4_msgs/msg/VehicleCommandPubSubTypes.h"
#include "px4_msgs/msg/VehicleOdometryPubSubTypes.h"
#include "px4_msgs/msg/VehicleStatusPubSubTypes.h"

namespace evrace::flightsim {
namespace {

namespace px4 = core::px4;
namespace topics = core::topics;
namespace rs = evrace_msgs::msg::RaceStatus_Constants;
using namespace std::chrono_literals;

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

core::ParticipantOptions participant(const std::string& name) {
  core::ParticipantOptions o;
  o.node_name = name;
  o.domain_id = 1 + static_cast<int>((::getpid() + 131) % 230);  // ours: parallel runs never meet
  o.profiles_file = EVRACE_QOS_FILE;
  return o;
}

FlightsimParams test_params() {
  FlightsimParams p;
  p.linger_s = 0.2;
  p.time_limit_s = 60;
  return p;
}

std::unique_ptr<FlightsimNode> make_node(const FlightsimParams& p = test_params()) {
  FlightsimNodeOptions o;
  o.participant = participant("flightsim");
  return std::make_unique<FlightsimNode>(p, o);
}

// Polls `pred` every 5 ms until it holds or `timeout` passes.
bool eventually(const std::function<bool()>& pred, std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < until) {
    if (pred()) return true;
    std::this_thread::sleep_for(5ms);
  }
  return pred();
}

// The controller's side: PX4's /fmu/in writers (reliable, as px4_ros_com's examples), readers of
// everything the simulator publishes, and a 20 Hz heartbeat thread with an optional setpoint.
class FakeController {
 public:
  // NED velocity to send with each heartbeat; nullopt: heartbeat only.
  using SetpointFn = std::function<std::optional<std::array<float, 3>>()>;

  FakeController()
      : participant_(participant("controller")),
        heartbeat_(participant_, topics::kFmuOffboardControlMode, core::profiles::default_writer),
        setpoint_(participant_, topics::kFmuTrajectorySetpoint, core::profiles::default_writer),
        command_(participant_, topics::kFmuVehicleCommand, core::profiles::default_writer),
        odometry_(participant_, topics::kFmuVehicleOdometry,
                  [this](px4_msgs::msg::VehicleOdometry& m) {
                    std::lock_guard lock(mutex_);
                    odometry_msg_ = m;
                  },
                  core::profiles::sensor_reader),
        status_(participant_, topics::kFmuVehicleStatus,
                [this](px4_msgs::msg::VehicleStatus& m) {
                  std::lock_guard lock(mutex_);
                  status_msgs_.push_back(m);
                },
                core::profiles::sensor_reader),
        ack_(participant_, topics::kFmuVehicleCommandAck,
             [this](px4_msgs::msg::VehicleCommandAck& m) {
               std::lock_guard lock(mutex_);
               acks_.push_back(m);
             },
             core::profiles::sensor_reader),
        sim_odometry_(participant_, topics::kSimOdometry,
                      [this](nav_msgs::msg::Odometry& m) {
                        std::lock_guard lock(mutex_);
                        sim_odometry_msg_ = m;
                      },
                      core::profiles::sensor_reader),
        race_status_(participant_, topics::kSimRaceStatus,
                     [this](evrace_msgs::msg::RaceStatus& m) {
                       std::lock_guard lock(mutex_);
                       race_status_msgs_.push_back(m);
                     },
                     core::profiles::default_reader),
        events_(participant_, topics::kEvents,
                [this](event_camera_msgs::msg::EventPacket& m) {
                  std::lock_guard lock(mutex_);
                  packets_.push_back({m.seq(), core::from_time_msg(m.header().stamp()), m.encoding(),
                                      m.width(), m.height(), m.events().size()});
                },
                core::profiles::sensor_reader) {}

  ~FakeController() { stop_heartbeat(); }

  bool wait_matched() {
    const auto t = 10s;
    return heartbeat_.wait_for_matched(1, t) && setpoint_.wait_for_matched(1, t) &&
           command_.wait_for_matched(1, t) && odometry_.wait_for_matched(1, t) &&
           status_.wait_for_matched(1, t) && ack_.wait_for_matched(1, t) &&
           sim_odometry_.wait_for_matched(1, t) && race_status_.wait_for_matched(1, t) &&
           events_.wait_for_matched(1, t);
  }

  void start_heartbeat(SetpointFn setpoint) {
    stop_heartbeat();
    running_ = true;
    thread_ = std::thread([this, setpoint = std::move(setpoint)] {
      while (running_) {
        px4::OffboardControlMode hb;
        hb.timestamp_us = static_cast<uint64_t>(core::monotonic_ns() / 1000);
        hb.velocity = true;
        heartbeat_.publish(px4::to_msg(hb));
        if (setpoint) {
          if (const auto v = setpoint()) {
            px4::TrajectorySetpoint sp;
            sp.timestamp_us = hb.timestamp_us;
            sp.velocity = *v;
            setpoint_.publish(px4::to_msg(sp));
          }
        }
        std::this_thread::sleep_for(50ms);
      }
    });
  }
  void stop_heartbeat() {
    running_ = false;
    if (thread_.joinable()) thread_.join();
  }

  void command(uint32_t id, float p1 = 0, float p2 = 0, float p3 = 0) {
    px4::VehicleCommand c;
    c.command = id;
    c.param1 = p1;
    c.param2 = p2;
    c.param3 = p3;
    ASSERT_TRUE(command_.publish(px4::to_msg(c)));
  }
  void offboard() { command(px4::kCmdDoSetMode, px4::kModeFlagCustom, px4::kCustomMainModeOffboard); }
  void arm() { command(px4::kCmdComponentArmDisarm, 1); }

  // Heartbeat + offboard + arm, until vehicle_status says so.
  bool take_control(SetpointFn setpoint) {
    start_heartbeat(std::move(setpoint));
    std::this_thread::sleep_for(150ms);  // a few heartbeats first, as PX4 wants
    offboard();
    arm();
    return eventually(
        [this] {
          const auto s = last_status();
          return s && s->nav_state() == px4::kNavStateOffboard &&
                 s->arming_state() == px4::kArmingStateArmed;
        },
        5s);
  }

  struct PacketSeen {
    uint64_t seq;
    int64_t stamp_ns;
    std::string encoding;
    uint32_t width, height;
    size_t bytes;
  };

  std::optional<px4_msgs::msg::VehicleStatus> last_status() const {
    std::lock_guard lock(mutex_);
    if (status_msgs_.empty()) return std::nullopt;
    return status_msgs_.back();
  }
  size_t status_count() const {
    std::lock_guard lock(mutex_);
    return status_msgs_.size();
  }
  std::vector<px4_msgs::msg::VehicleCommandAck> acks() const {
    std::lock_guard lock(mutex_);
    return acks_;
  }
  std::optional<px4_msgs::msg::VehicleOdometry> odometry() const {
    std::lock_guard lock(mutex_);
    return odometry_msg_;
  }
  std::optional<nav_msgs::msg::Odometry> sim_odometry() const {
    std::lock_guard lock(mutex_);
    return sim_odometry_msg_;
  }
  std::vector<evrace_msgs::msg::RaceStatus> race_status() const {
    std::lock_guard lock(mutex_);
    return race_status_msgs_;
  }
  std::vector<PacketSeen> packets() const {
    std::lock_guard lock(mutex_);
    return packets_;
  }

 private:
  core::Participant participant_;
  core::Publisher<px4_msgs::msg::OffboardControlModePubSubType> heartbeat_;
  core::Publisher<px4_msgs::msg::TrajectorySetpointPubSubType> setpoint_;
  core::Publisher<px4_msgs::msg::VehicleCommandPubSubType> command_;
  mutable std::mutex mutex_;
  std::optional<px4_msgs::msg::VehicleOdometry> odometry_msg_;
  std::vector<px4_msgs::msg::VehicleStatus> status_msgs_;
  std::vector<px4_msgs::msg::VehicleCommandAck> acks_;
  std::optional<nav_msgs::msg::Odometry> sim_odometry_msg_;
  std::vector<evrace_msgs::msg::RaceStatus> race_status_msgs_;
  std::vector<PacketSeen> packets_;
  core::Subscriber<px4_msgs::msg::VehicleOdometryPubSubType> odometry_;
  core::Subscriber<px4_msgs::msg::VehicleStatusPubSubType> status_;
  core::Subscriber<px4_msgs::msg::VehicleCommandAckPubSubType> ack_;
  core::Subscriber<nav_msgs::msg::OdometryPubSubType> sim_odometry_;
  core::Subscriber<evrace_msgs::msg::RaceStatusPubSubType> race_status_;
  core::Subscriber<event_camera_msgs::msg::EventPacketPubSubType> events_;
  std::atomic<bool> running_{false};
  std::thread thread_;
};


std::array<float, 3> ned(float x, float y, float z) { return {x, y, z}; }

TEST(FlightsimNode, GivenNoHeartbeat_WhenOffboardIsAsked_ThenDenied_AndUnknownCommandsUnsupported) {
  auto node = make_node();
  FakeController ctl;
  node->start();
  ASSERT_TRUE(ctl.wait_matched());
  // The acks are best effort (as PX4's): one sent before the node's writer has discovered our
  // reader is lost, so the commands are repeated (every 250 ms) until both are answered.
  auto answered = [&](uint32_t command) {
    for (const auto& a : ctl.acks()) {
      if (a.command() == command) return true;
    }
    return false;
  };
  auto next_send = std::chrono::steady_clock::now();
  ASSERT_TRUE(eventually(
      [&] {
        if (std::chrono::steady_clock::now() >= next_send) {
          if (!answered(px4::kCmdDoSetMode)) ctl.offboard();
          if (!answered(31000)) ctl.command(31000);  // not a command PX4 knows here
          next_send += 250ms;
        }
        return answered(px4::kCmdDoSetMode) && answered(31000);
      },
      5s));
  for (const auto& a : ctl.acks()) {
    if (a.command() == px4::kCmdDoSetMode) {
      EXPECT_EQ(a.result(), px4::kResultDenied);
    }
    if (a.command() == 31000u) {
      EXPECT_EQ(a.result(), px4::kResultUnsupported);
    }
  }
  // vehicle_status keeps coming (10 Hz) and never says offboard or armed.
  const size_t seen = ctl.status_count();
  ASSERT_TRUE(eventually([&] { return ctl.status_count() >= seen + 2; }, 3s));
  EXPECT_NE(ctl.last_status()->nav_state(), px4::kNavStateOffboard);
  EXPECT_EQ(ctl.last_status()->arming_state(), px4::kArmingStateDisarmed);
  const FlightsimCounters c = node->counters();
  EXPECT_GE(c.px4.commands, 2u);
  EXPECT_EQ(c.px4.denied_commands, c.px4.commands);  // every one of them refused
  EXPECT_EQ(c.listener_errors, 0u);
  const auto race = ctl.race_status();
  ASSERT_FALSE(race.empty());
  EXPECT_EQ(race.back().state(), rs::STATE_IDLE);
  EXPECT_EQ(race.back().gate_count(), 4u);
  node->stop();
  EXPECT_EQ(node->result().end, FlightsimEnd::Stopped);
}

TEST(FlightsimNode, GivenHeartbeatOffboardAndArm_WhenClimbingInNed_ThenOdometryRisesAndEventsFlow) {
  auto node = make_node();
  FakeController ctl;
  node->start();
  ASSERT_TRUE(ctl.wait_matched());
  ASSERT_TRUE(ctl.take_control([] { return ned(0, 0, -1); }));
  for (const auto& a : ctl.acks()) EXPECT_EQ(a.result(), px4::kResultAccepted) << a.command();
  ASSERT_TRUE(eventually(
      [&] {
        const auto o = ctl.odometry();
        const auto s = ctl.sim_odometry();
        return o && s && o->position()[2] < -0.3f && s->pose().pose().position().z() > 0.3;
      },
      5s));
  const auto o = *ctl.odometry();
  EXPECT_EQ(o.pose_frame(), px4_msgs::msg::VehicleOdometry_Constants::POSE_FRAME_NED);
  EXPECT_LT(o.velocity()[2], -0.3f);  // NED: climbing is negative z
  const auto s = *ctl.sim_odometry();
  EXPECT_EQ(s.header().frame_id(), "map");
  EXPECT_EQ(s.child_frame_id(), "base_link");
  EXPECT_GT(s.twist().twist().linear().z(), 0.3);  // body FLU, level: up
  // Start on the floor, facing gate 0: x/y have not moved (ENU x = NED y).
  EXPECT_NEAR(s.pose().pose().position().x(), node->track().start.x(), 0.05);
  EXPECT_NEAR(o.position()[1], node->track().start.x(), 0.05);

  const auto packets = ctl.packets();
  ASSERT_GE(packets.size(), 20u);
  for (size_t i = 1; i < packets.size(); ++i) {
    EXPECT_GT(packets[i].seq, packets[i - 1].seq);
    EXPECT_GE(packets[i].stamp_ns, packets[i - 1].stamp_ns);
  }
  EXPECT_GE(packets.front().stamp_ns, node->start_time_ns());
  EXPECT_LE(packets.back().stamp_ns, core::now_ns());
  EXPECT_EQ(packets.back().encoding, "evt3");
  EXPECT_EQ(packets.back().width, node->resolution().width);
  EXPECT_EQ(packets.back().height, node->resolution().height);
  EXPECT_TRUE(eventually([&] { return ctl.race_status().back().state() == rs::STATE_RACING; }, 2s));
  node->stop();
  const FlightsimResult r = node->result();
  EXPECT_TRUE(r.takeoff_s.has_value());
  EXPECT_FALSE(r.path.empty());
  EXPECT_GT(r.counters.events, 0u);
  EXPECT_GE(r.counters.packets, packets.size());
  EXPECT_GT(r.counters.px4.setpoints, 0u);
}

TEST(FlightsimNode, GivenOffboard_WhenTheHeartbeatStops_ThenPx4HoldsWithinOffboardLoss) {
  auto node = make_node();
  FakeController ctl;
  node->start();
  ASSERT_TRUE(ctl.wait_matched());
  ASSERT_TRUE(ctl.take_control([] { return ned(0, 0, -0.5f); }));
  std::this_thread::sleep_for(300ms);
  ctl.stop_heartbeat();
  const auto t0 = std::chrono::steady_clock::now();
  ASSERT_TRUE(eventually(
      [&] { return ctl.last_status()->nav_state() == px4::kNavStateAutoLoiter; }, 4s));
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GT(s, 0.5);  // not before COM_OF_LOSS_T (1 s after the last heartbeat)
  EXPECT_LT(s, 2.0);
  EXPECT_EQ(ctl.last_status()->arming_state(), px4::kArmingStateArmed);
  EXPECT_EQ(node->counters().px4.offboard_losses, 1u);
  node->stop();
}

TEST(FlightsimNode, GivenOffboardAndArmed_WhenSetpointsAreNaN_ThenTheyAreRejectedAndTheVehicleStays) {
  auto node = make_node();
  FakeController ctl;
  node->start();
  ASSERT_TRUE(ctl.wait_matched());
  ASSERT_TRUE(ctl.take_control([] { return ned(kNaN, 0, -1); }));
  ASSERT_TRUE(eventually([&] { return node->counters().px4.rejected_setpoints >= 15; }, 5s));
  const FlightsimCounters c = node->counters();
  EXPECT_EQ(c.px4.setpoints, 0u);
  EXPECT_EQ(c.listener_errors, 0u);
  const auto s = ctl.sim_odometry();
  ASSERT_TRUE(s);
  EXPECT_NEAR(s->pose().pose().position().z(), 0.0, 1e-6);
  EXPECT_NEAR(s->pose().pose().position().x(), node->track().start.x(), 1e-6);
  EXPECT_NEAR(s->pose().pose().position().y(), node->track().start.y(), 1e-6);
  EXPECT_TRUE(node->status().on_ground);
  node->stop();
}

TEST(FlightsimNode, GivenAClimbIntoTheCeiling_ThenTheRaceEndsCrashed_AbortedWithTheReason_AndTheNodeStops) {
  auto node = make_node();
  FakeController ctl;
  node->start();
  ASSERT_TRUE(ctl.wait_matched());
  ASSERT_TRUE(ctl.take_control([] { return ned(0, 0, -3); }));
  ASSERT_TRUE(node->wait_finished(8s));
  const FlightsimResult r = node->result();
  EXPECT_EQ(r.end, FlightsimEnd::Crashed);
  EXPECT_NE(r.reason.find("ceiling"), std::string::npos) << r.reason;
  EXPECT_GE(r.sim_time_s, r.end_time_s + 0.2 - 0.01);  // lingered
  ASSERT_TRUE(eventually([&] { return ctl.race_status().back().state() == rs::STATE_ABORTED; }, 2s));
  EXPECT_NE(ctl.race_status().back().message().find("ceiling"), std::string::npos);
  EXPECT_FALSE(node->error());
}

// A writer whose samples carry a bool byte that is neither 0 nor 1 (after the 4-byte
// encapsulation and the uint64 timestamp): generated deserialize() throws on it.
class CorruptOffboardPubSub : public px4_msgs::msg::OffboardControlModePubSubType {
 public:
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    if (!px4_msgs::msg::OffboardControlModePubSubType::serialize(data, payload)) return false;
    payload->data[4 + 8] = 7;  // "position"
    return true;
  }
};

TEST(FlightsimNode, GivenCorruptHeartbeats_WhenReceived_ThenDroppedWithoutHarm_AndGoodOnesStillCount) {
  auto node = make_node();
  FakeController ctl;
  core::Participant bad_peer(participant("corrupt"));
  core::Publisher<CorruptOffboardPubSub> bad(bad_peer, topics::kFmuOffboardControlMode,
                                             core::profiles::default_writer);
  node->start();
  ASSERT_TRUE(ctl.wait_matched());
  ASSERT_TRUE(bad.wait_for_matched(1, 10s));
  px4::OffboardControlMode hb;
  hb.velocity = true;
  for (int i = 0; i < 5; ++i) ASSERT_TRUE(bad.publish(px4::to_msg(hb)));
  std::this_thread::sleep_for(200ms);
  EXPECT_EQ(node->counters().px4.heartbeats, 0u);
  ctl.offboard();  // no valid heartbeat: denied
  ASSERT_TRUE(eventually([&] { return !ctl.acks().empty(); }, 5s));
  EXPECT_EQ(ctl.acks()[0].result(), px4::kResultDenied);
  ctl.start_heartbeat({});
  EXPECT_TRUE(eventually([&] { return node->counters().px4.heartbeats >= 2; }, 5s));
  EXPECT_EQ(node->counters().listener_errors, 0u);
  EXPECT_FALSE(node->error());
  node->stop();
}

// A one-gate track flown by a position loop on the truth: up to the opening's height, then
// through it along its normal.
TEST(FlightsimNode, GivenAOneGateTrack_WhenFlownThroughTheGate_ThenTheRaceFinishes) {
  FlightsimParams p = test_params();
  p.track = "random:3:1";
  auto node = make_node(p);
  const sim::Gate gate = node->track().gates.front();
  FakeController ctl;
  node->start();
  ASSERT_TRUE(ctl.wait_matched());
  const Eigen::Vector3d normal(std::cos(gate.yaw), std::sin(gate.yaw), 0);
  auto fly = [&]() -> std::optional<std::array<float, 3>> {
    const auto s = ctl.sim_odometry();
    if (!s) return ned(0, 0, 0);
    const auto& q = s->pose().pose().position();
    const Eigen::Vector3d pos(q.x(), q.y(), q.z());
    const Eigen::Vector3d to_gate = gate.centre - pos;
    const Eigen::Vector3d lateral = to_gate - normal * normal.dot(to_gate);
    Eigen::Vector3d v = 1.5 * lateral;  // ENU
    v.z() = 1.5 * to_gate.z();
    if (std::abs(to_gate.z()) < 0.2) v += 1.2 * normal;  // level with the opening: go
    const Eigen::Vector3d n = enu_to_ned(v);
    return ned(static_cast<float>(n.x()), static_cast<float>(n.y()), static_cast<float>(n.z()));
  };
  ASSERT_TRUE(ctl.take_control(fly));
  ASSERT_TRUE(node->wait_finished(9s)) << node->status().sim_time_s;
  const FlightsimResult r = node->result();
  EXPECT_EQ(r.end, FlightsimEnd::Finished) << r.reason;
  EXPECT_EQ(r.gates_in_order, 1);
  EXPECT_EQ(r.laps_done, 1);
  ASSERT_EQ(r.crossings.size(), 1u);
  EXPECT_TRUE(r.crossings[0].in_order);
  EXPECT_GT(r.race_time_s, 0.5);
  ASSERT_TRUE(eventually([&] { return ctl.race_status().back().state() == rs::STATE_FINISHED; }, 2s));
  EXPECT_EQ(ctl.race_status().back().gate_index(), 1u);
}

// ---- parameters ----

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(FlightsimParams, GivenTheShippedFile_ThenItIsTheTablesYaml_AndLoadsBackToTheDefaults) {
  const core::ParamTable<FlightsimParams>& table = flightsim_param_table();
  const std::string path = std::string(EVRACE_SOURCE_DIR) + "/params/flightsim.yaml";
  const std::string expected = table.yaml();
  if (read_text(path) != expected) {
    const std::string out = testing::TempDir() + "flightsim.yaml";
    std::ofstream(out) << expected;
    ADD_FAILURE() << path << " differs from the parameter table; the generated file is " << out;
  }
  const FlightsimParams loaded = load_flightsim_params(path, {});
  const FlightsimParams defaults{};
  for (const core::ParamDoc& d : table.docs()) {
    EXPECT_EQ(table.value_text(d.key, loaded), table.value_text(d.key, defaults)) << d.key;
  }
}

TEST(FlightsimParams, GivenTheReadme_ThenItsParameterTableIsTheTablesMarkdown) {
  const std::string path = std::string(EVRACE_SOURCE_DIR) + "/components/flightsim/README.md";
  const std::string text = read_text(path);
  const std::string begin = "<!-- params:begin flightsim -->\n";
  const std::string end = "<!-- params:end flightsim -->";
  const std::string expected = flightsim_param_table().markdown();
  const size_t b = text.find(begin), e = text.find(end);
  if (b == std::string::npos || e == std::string::npos || b > e ||
      text.substr(b + begin.size(), e - b - begin.size()) != expected) {
    const std::string out = testing::TempDir() + "flightsim_params.md";
    std::ofstream(out) << expected;
    ADD_FAILURE() << path << ": the lines between the params markers differ from the table; the "
                  << "generated table is " << out;
  }
}

std::string load_error(const std::vector<std::string>& overrides) {
  try {
    load_flightsim_params("", overrides);
  } catch (const core::ParamError& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(FlightsimParams, GivenBadValues_WhenLoaded_ThenParamErrorNamesTheKey) {
  EXPECT_NE(load_error({"physics_dt_s:=0"}).find("flightsim.physics_dt_s = 0 is out of range"),
            std::string::npos)
      << load_error({"physics_dt_s:=0"});
  EXPECT_NE(load_error({"vehicle.k_xy:=-1"}).find("vehicle.k_xy"), std::string::npos);
  EXPECT_NE(load_error({"encoding:=mp4"}).find("encoding"), std::string::npos);
  EXPECT_NE(load_error({"track:=oval"}).find("track"), std::string::npos) << load_error({"track:=oval"});
  EXPECT_NE(load_error({"px4.offboard_los_s:=2"}).find("offboard_los_s"), std::string::npos);
  EXPECT_EQ(load_error({"track:=random:7:3", "laps:=2", "px4.land_speed:=0.5"}), "(no error)");
  const FlightsimParams p = load_flightsim_params("", {"track:=random:7:3", "laps:=2"});
  EXPECT_EQ(p.track, "random:7:3");
  EXPECT_EQ(p.laps, 2);
}

}  // namespace
}  // namespace evrace::flightsim
