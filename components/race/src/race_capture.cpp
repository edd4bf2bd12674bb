#include "evrace/race/race_capture.hpp"

#include <fmt/core.h>

#include <deque>
#include <map>
#include <stdexcept>
#include <vector>

#include "evrace/bag/bag_reader.hpp"
#include "evrace/bag/qos_yaml.hpp"
#include "evrace/core/interfaces.hpp"
#include "evrace/core/px4_messages.hpp"
#include "evrace/core/time_msg.hpp"
#include "evrace/msgs/cdr.hpp"
#include "evrace/planner/target_message.hpp"
#include "evrace/recorder/rosbag_writer.hpp"
#include "px4_msgs/msg/OffboardControlModePubSubTypes.h"
#include "px4_msgs/msg/TrajectorySetpointPubSubTypes.h"
#include "px4_msgs/msg/VehicleCommandPubSubTypes.h"
#include "px4_msgs/msg/VehicleOdometryPubSubTypes.h"
#include "px4_msgs/msg/VehicleStatusPubSubTypes.h"
#include "vision_msgs/msg/Detection2DArrayPubSubTypes.h"

namespace evrace::race {

namespace {

namespace px4 = core::px4;
namespace topics = core::topics;

std::string qos(bag::Reliability reliability) {
  bag::OfferedQos q;
  q.reliability = reliability;
  return bag::offered_qos_yaml({q});
}

}  // namespace

BagCapture::BagCapture(const std::filesystem::path& folder) {
  recorder::RosbagWriterOptions options;
  options.folder = folder;
  options.sync_chunks = false;
  writer_ = std::make_unique<recorder::RosbagWriter>(options);
  const std::string reliable = qos(bag::Reliability::Reliable);
  const std::string best_effort = qos(bag::Reliability::BestEffort);
  detections_ = writer_->add_topic(std::string(topics::kDetections), "vision_msgs/msg/Detection2DArray", reliable);
  odometry_ = writer_->add_topic(std::string(topics::kFmuVehicleOdometry), "px4_msgs/msg/VehicleOdometry", best_effort);
  status_ = writer_->add_topic(std::string(topics::kFmuVehicleStatus), "px4_msgs/msg/VehicleStatus", best_effort);
  heartbeat_ = writer_->add_topic(std::string(topics::kFmuOffboardControlMode),
                                  "px4_msgs/msg/OffboardControlMode", reliable);
  setpoint_ = writer_->add_topic(std::string(topics::kFmuTrajectorySetpoint), "px4_msgs/msg/TrajectorySetpoint",
                                 reliable);
  command_ = writer_->add_topic(std::string(topics::kFmuVehicleCommand), "px4_msgs/msg/VehicleCommand", reliable);
}

BagCapture::~BagCapture() {
  try {
    close();
  } catch (const std::exception&) {  // a destructor must not throw; close() explicitly to see it
  }
}

void BagCapture::close() { writer_->close(); }
uint64_t BagCapture::messages() const { return writer_->messages(); }

void BagCapture::on_detections(int64_t t_ns, int64_t window_ns, std::span<const planner::GateBox> boxes) {
  const auto t = static_cast<uint64_t>(t_ns);
  writer_->write(detections_, t, t,
                 msgs::to_cdr<vision_msgs::msg::Detection2DArrayPubSubType>(planner::detection_array(window_ns, "event_camera", boxes)));
}

void BagCapture::on_tick(int64_t t_ns, const px4::VehicleOdometry& odometry, const px4::VehicleStatus& status,
                         const controller::OffboardOutputs& out) {
  const auto t = static_cast<uint64_t>(t_ns);
  writer_->write(odometry_, t, t, msgs::to_cdr<px4_msgs::msg::VehicleOdometryPubSubType>(px4::to_msg(odometry)));
  writer_->write(status_, t, t, msgs::to_cdr<px4_msgs::msg::VehicleStatusPubSubType>(px4::to_msg(status)));
  writer_->write(heartbeat_, t, t,
                 msgs::to_cdr<px4_msgs::msg::OffboardControlModePubSubType>(px4::to_msg(out.heartbeat)));
  writer_->write(setpoint_, t, t, msgs::to_cdr<px4_msgs::msg::TrajectorySetpointPubSubType>(px4::to_msg(out.setpoint)));
  for (const px4::VehicleCommand& c : out.commands) {
    writer_->write(command_, t, t, msgs::to_cdr<px4_msgs::msg::VehicleCommandPubSubType>(px4::to_msg(c)));
  }
}

ReplayResult replay_capture(const std::filesystem::path& bag_path, const StackConfig& config) {
  const std::unique_ptr<bag::BagReader> reader = bag::open_bag(bag_path);
  // A capture must be complete: a truncated file would replay a prefix and look equal.
  std::map<std::string, uint64_t> counts;
  for (const bag::BagTopic& topic : reader->topics()) {
    if (topic.message_count == 0) {
      throw std::runtime_error(fmt::format("{}: topic {} has no message count (a truncated or unfinished "
                                           "capture; `evrace bag recover` it first)",
                                           bag_path.string(), topic.name));
    }
    counts[topic.name] = topic.message_count;
  }
  if (counts.empty()) {
    throw std::runtime_error(fmt::format("{}: no summary of its topics (a truncated or unfinished capture; "
                                         "`evrace bag recover` it first)",
                                         bag_path.string()));
  }
  RaceStack stack(config);
  stack.start(0);
  ReplayResult result;
  std::optional<px4::VehicleOdometry> odometry;
  std::map<std::string, uint64_t> index;  // messages seen per topic
  struct Expected {
    std::string topic;
    std::vector<uint8_t> cdr;
  };
  std::deque<Expected> expected;  // the replayed tick's outputs, in the order they were recorded
  bag::BagMessage m;
  auto fail = [&](const std::string& what) {
    if (result.equal) {
      result.equal = false;
      result.first_difference = what;
    }
  };
  while (reader->next(m)) {
    const std::string& topic = m.topic->name;
    const uint64_t i = index[topic]++;
    const auto where = [&] { return fmt::format("{} #{} (log time {} ns)", topic, i, m.log_time_ns); };
    const auto t = static_cast<int64_t>(m.log_time_ns);
    if (topic == topics::kDetections) {
      vision_msgs::msg::Detection2DArray msg;
      if (!msgs::from_cdr<vision_msgs::msg::Detection2DArrayPubSubType>(m.data, msg)) {
        throw std::runtime_error(where() + ": does not decode as vision_msgs/msg/Detection2DArray");
      }
      const std::vector<planner::GateBox> boxes = planner::gate_boxes(msg);
      stack.on_detections(t, core::from_time_msg(msg.header().stamp()), boxes);
      ++result.detections;
    } else if (topic == topics::kFmuVehicleOdometry) {
      px4_msgs::msg::VehicleOdometry msg;
      px4::VehicleOdometry o;
      if (!msgs::from_cdr<px4_msgs::msg::VehicleOdometryPubSubType>(m.data, msg) || !px4::from_msg(msg, o)) {
        throw std::runtime_error(where() + ": not a NED px4_msgs/msg/VehicleOdometry");
      }
      odometry = o;
    } else if (topic == topics::kFmuVehicleStatus) {
      px4_msgs::msg::VehicleStatus msg;
      if (!msgs::from_cdr<px4_msgs::msg::VehicleStatusPubSubType>(m.data, msg)) {
        throw std::runtime_error(where() + ": does not decode as px4_msgs/msg/VehicleStatus");
      }
      if (!odometry) throw std::runtime_error(where() + ": a tick's status before its odometry");
      if (!expected.empty()) fail(fmt::format("{}: {} recorded output(s) missing before it", where(), expected.size()));
      expected.clear();
      // The capture's status carries landed; the wire's does not (from_msg derives it).
      px4::VehicleStatus status = px4::from_msg(msg);
      const controller::OffboardOutputs out = stack.tick(t, *odometry, status);
      ++result.ticks;
      expected.push_back({std::string(topics::kFmuOffboardControlMode),
                          msgs::to_cdr<px4_msgs::msg::OffboardControlModePubSubType>(px4::to_msg(out.heartbeat))});
      expected.push_back({std::string(topics::kFmuTrajectorySetpoint),
                          msgs::to_cdr<px4_msgs::msg::TrajectorySetpointPubSubType>(px4::to_msg(out.setpoint))});
      for (const px4::VehicleCommand& c : out.commands) {
        expected.push_back({std::string(topics::kFmuVehicleCommand),
                            msgs::to_cdr<px4_msgs::msg::VehicleCommandPubSubType>(px4::to_msg(c))});
      }
    } else if (topic == topics::kFmuOffboardControlMode || topic == topics::kFmuTrajectorySetpoint ||
               topic == topics::kFmuVehicleCommand) {
      ++result.outputs_compared;
      if (expected.empty()) {
        fail(where() + ": recorded, but the replayed stack sent nothing more at this tick");
      } else if (expected.front().topic != topic) {
        fail(fmt::format("{}: recorded, the replayed stack sent {} instead", where(), expected.front().topic));
        expected.pop_front();
      } else {
        if (expected.front().cdr != m.data) fail(where() + ": the replayed message differs");
        expected.pop_front();
      }
    }
  }
  if (!expected.empty()) fail(fmt::format("the replayed stack sent {} output(s) after the capture's end", expected.size()));
  for (const auto& [topic, count] : counts) {
    if (index[topic] != count) {
      throw std::runtime_error(fmt::format("{}: {} has {} of the {} messages its summary lists",
                                           bag_path.string(), topic, index[topic], count));
    }
  }
  return result;
}

}  // namespace evrace::race
