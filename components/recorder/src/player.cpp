#include "evrace/recorder/player.hpp"

#include <fmt/core.h>
#include <fastrtps/attributes/PublisherAttributes.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>

#include <algorithm>
#include <thread>

#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>

#include "evrace/bag/bag_error.hpp"
#include "evrace/bag/qos_yaml.hpp"
#include "evrace/core/logging.hpp"
#include "evrace/msgs/schemas.hpp"
#include "evrace/recorder/qos_mapping.hpp"
#include "evrace/recorder/raw_type.hpp"

namespace evrace::recorder {

namespace dds = eprosima::fastdds::dds;

namespace {

bool has_writer_profile(const std::string& name) {
  eprosima::fastrtps::PublisherAttributes unused;
  return eprosima::fastrtps::xmlparser::XMLProfileManager::fillPublisherAttributes(name, unused, false) ==
         eprosima::fastrtps::xmlparser::XMLP_ret::XML_OK;
}

}  // namespace

Player::Player(const std::filesystem::path& bag, PlayerOptions options, core::ParticipantOptions participant)
    : path_(bag), options_(std::move(options)) {
  if (!(options_.rate > 0)) throw bag::BagError(fmt::format("play: --rate {} must be > 0", options_.rate));
  if (options_.start_offset_s < 0 || options_.duration_s < 0) {
    throw bag::BagError("play: --start-offset-s and --duration-s must be >= 0");
  }
  std::unique_ptr<bag::BagReader> reader = bag::open_bag(path_);
  const std::vector<bag::BagTopic> topics = reader->topics();
  for (const std::string& wanted : options_.topics) {
    const bool found = std::any_of(topics.begin(), topics.end(), [&](const bag::BagTopic& t) { return t.name == wanted; });
    if (!found) throw bag::BagError(fmt::format("{}: no topic {} in the bag (--topics)", path_.string(), wanted));
  }
  if (participant.node_name.empty()) participant.node_name = "player";
  participant_ = std::make_unique<core::Participant>(participant);
  core::Logger log("player");
  for (const bag::BagTopic& t : topics) {
    if (!selected(t.name)) continue;
    Output out;
    out.bag_topic = t.name;
    out.topic = participant_->names().resolve(t.name);
    out.type = t.type;
    if (options_.as_event_packet && t.type == "event_array_msgs/msg/EventArray") {
      out.type = "event_camera_msgs/msg/EventPacket";
    }
    std::vector<bag::OfferedQos> offered;
    if (!t.offered_qos_profiles.empty()) {
      offered = bag::parse_offered_qos_yaml(t.offered_qos_profiles, path_.string() + " topic " + t.name);
    }
    // The recorded profiles decide (reliable unless every recorded writer was best effort, as
    // rosbag2 does); a bag without them falls back to the XML profile named after the topic.
    if (!offered.empty()) {
      out.reliable = std::any_of(offered.begin(), offered.end(), [](const bag::OfferedQos& q) {
        return q.reliability != bag::Reliability::BestEffort;
      });
      out.profile = out.reliable ? core::profiles::reliable_writer : core::profiles::sensor_writer;
    } else {
      out.profile = has_writer_profile(out.topic) ? out.topic : core::profiles::reliable_writer;
    }
    dds::DataWriterQos qos;
    if (participant_->dds_publisher()->get_datawriter_qos_from_profile(out.profile, qos) != ReturnCode_t::RETCODE_OK) {
      throw core::DdsError(fmt::format("{}: no data_writer profile '{}' (playing {})", participant_->profiles_file(),
                                       out.profile, out.topic));
    }
    if (!offered.empty()) {
      bag::OfferedQos first = offered.front();
      first.reliability = out.reliable ? bag::Reliability::Reliable : bag::Reliability::BestEffort;
      apply_offered(first, qos);
    }
    out.reliable = qos.reliability().kind == dds::RELIABLE_RELIABILITY_QOS;
    std::string dds_type;
    try {
      dds_type = msgs::dds_type_name(out.type);
    } catch (const std::invalid_argument&) {
      throw bag::BagError(fmt::format("{}: topic {} has type '{}', not a ROS type name", path_.string(), t.name, t.type));
    }
    dds::Topic* topic = participant_->topic(out.topic, dds::TypeSupport(new RawPubSubType(dds_type)));
    out.writer = participant_->dds_publisher()->create_datawriter(topic, qos);
    if (out.writer == nullptr) {
      throw core::DdsError(fmt::format("cannot create DataWriter on {} ({}, profile '{}')", out.topic, out.type, out.profile));
    }
    if (!msgs::ros2msg_text(out.type)) log.info("{}: type {} unknown to evrace, played as raw bytes", t.name, t.type);
    output_by_topic_[t.name] = outputs_.size();
    outputs_.push_back(out);
  }
  if (outputs_.empty()) throw bag::BagError(fmt::format("{}: no topic to play", path_.string()));
}

Player::~Player() {
  for (Output& o : outputs_) {
    if (o.writer != nullptr) participant_->dds_publisher()->delete_datawriter(o.writer);
  }
}

bool Player::selected(const std::string& bag_topic) const {
  return options_.topics.empty() ||
         std::find(options_.topics.begin(), options_.topics.end(), bag_topic) != options_.topics.end();
}

void Player::wait_for_matched() {
  if (options_.wait_for_matched_s <= 0) return;
  const auto deadline = std::chrono::steady_clock::now() +
                        std::chrono::milliseconds(static_cast<int64_t>(options_.wait_for_matched_s * 1000));
  for (const Output& o : outputs_) {
    while (std::chrono::steady_clock::now() < deadline) {
      dds::PublicationMatchedStatus status;
      o.writer->get_publication_matched_status(status);
      if (status.current_count > 0) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
}

PlayerCounters Player::play(const std::atomic<bool>& stop) {
  PlayerCounters c;
  wait_for_matched();
  const auto offset_ns = static_cast<uint64_t>(options_.start_offset_s * 1e9);
  const auto duration_ns = static_cast<uint64_t>(options_.duration_s * 1e9);
  RawSample sample;
  while (!stop.load()) {
    std::unique_ptr<bag::BagReader> reader = bag::open_bag(path_);
    bag::BagMessage msg;
    bool have_first = false;
    uint64_t first_ns = 0;
    std::chrono::steady_clock::time_point wall_start;
    while (!stop.load() && reader->next(msg)) {
      if (!have_first) {
        first_ns = msg.log_time_ns + offset_ns;
        have_first = true;
        wall_start = std::chrono::steady_clock::now();
      }
      if (msg.log_time_ns < first_ns) continue;
      if (duration_ns > 0 && msg.log_time_ns >= first_ns + duration_ns) break;
      auto it = output_by_topic_.find(msg.topic->name);
      if (it == output_by_topic_.end()) continue;
      if (!options_.afap) {
        const auto due = wall_start + std::chrono::nanoseconds(static_cast<int64_t>(
                                          static_cast<double>(msg.log_time_ns - first_ns) / options_.rate));
        // Sleep in short steps so a stop request is seen within 50 ms.
        while (!stop.load()) {
          const auto now = std::chrono::steady_clock::now();
          if (now >= due) break;
          std::this_thread::sleep_for(std::min<std::chrono::steady_clock::duration>(due - now, std::chrono::milliseconds(50)));
        }
        const double late_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - due).count();
        c.late_max_ms = std::max(c.late_max_ms, late_ms);
      }
      sample.data.swap(msg.data);
      if (outputs_[it->second].writer->write(&sample)) {
        ++c.published;
      } else {
        ++c.publish_failures;
      }
    }
    if (!options_.loop) break;
    ++c.loops;
  }
  for (const Output& o : outputs_) {
    if (o.reliable) o.writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(5, 0));
  }
  return c;
}

}  // namespace evrace::recorder
