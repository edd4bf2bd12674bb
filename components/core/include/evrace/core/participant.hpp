#pragma once
// One Fast DDS DomainParticipant per node, configured from the XML profiles file
// (params/qos/evrace_qos.xml by default), with the node's ROS naming context.
//
//   Participant p({.node_name = "driver", .ns = "/drone1", .remaps = {"events:=/cam/events"}});
//   Publisher<event_camera_msgs::msg::EventPacketPubSubType> pub(p, "events",
//   profiles::sensor_writer);
//
// Endpoints (Publisher/Subscriber) must be destroyed before their Participant.

#include <fastdds/dds/core/status/StatusMask.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "evrace/core/topic_names.hpp"

namespace eprosima::fastdds::dds {
class DomainParticipant;
class DomainParticipantListener;
class Publisher;
class Subscriber;
class Topic;
}  // namespace eprosima::fastdds::dds

namespace evrace::core {

class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Profile names in params/qos/evrace_qos.xml (see params/qos/README.md).
namespace profiles {
inline constexpr const char* participant = "evrace_participant";
inline constexpr const char* sensor_writer = "evrace_sensor_writer";  // BEST_EFFORT KEEP_LAST 5
inline constexpr const char* sensor_reader = "evrace_sensor_reader";
inline constexpr const char* reliable_writer = "evrace_reliable_writer";  // recording, benchmarks
inline constexpr const char* reliable_reader = "evrace_reliable_reader";
inline constexpr const char* default_writer = "evrace_default_writer";  // ROS default QoS
inline constexpr const char* default_reader = "evrace_default_reader";
}  // namespace profiles

// How an endpoint picks its XML profile.
enum class QosLookup {
  topic_then_fallback,  // the profile named after the resolved ROS topic, else the fallback
                        // (rmw_fastrtps)
  fallback_only,        // always the named profile (benchmarks that compare profiles)
};

// Loads an XML profiles file into Fast DDS (profiles are process-wide). Throws DdsError naming the
// file when it is missing or malformed. Loading the same file again is a no-op.
void load_qos_profiles(const std::string& path);
// The file used when ParticipantOptions::profiles_file is empty: $FASTRTPS_DEFAULT_PROFILES_FILE,
// else params/qos/evrace_qos.xml under the working directory, else the one in the source tree.
std::string default_qos_profiles_file();
// Off: samples between participants of one process go through the transports (SHM/UDP) instead
// of a direct hand-over. Process-wide; call before creating participants (transport benchmarks).
void set_intraprocess_delivery(bool enabled);
// ROS_DOMAIN_ID, default 0; throws DdsError for a value that is not an integer in [0, 232].
int ros_domain_id();

struct ParticipantOptions {
  std::string node_name;  // required; also the DDS participant name
  std::string ns = "/";
  std::vector<std::string> remaps;  // "from:=to"
  std::string profiles_file;        // empty: default_qos_profiles_file()
  std::string participant_profile = profiles::participant;
  std::optional<int> domain_id;  // empty: ros_domain_id()
  // Given to create_participant itself: a listener set afterwards can miss endpoints discovered
  // in between (the recorder's discovery). It must outlive the participant.
  eprosima::fastdds::dds::DomainParticipantListener* listener = nullptr;
  eprosima::fastdds::dds::StatusMask listener_mask = eprosima::fastdds::dds::StatusMask::all();
};

class Participant {
 public:
  explicit Participant(ParticipantOptions options);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  const TopicNames& names() const { return names_; }
  const std::string& profiles_file() const { return profiles_file_; }
  int domain_id() const { return domain_id_; }

  eprosima::fastdds::dds::DomainParticipant* dds() const { return participant_; }
  eprosima::fastdds::dds::Publisher* dds_publisher() const { return publisher_; }
  eprosima::fastdds::dds::Subscriber* dds_subscriber() const { return subscriber_; }

  // The topic for a resolved ROS name, created on first use; the type is registered once.
  // Throws DdsError if the topic exists with another type.
  eprosima::fastdds::dds::Topic* topic(const std::string& ros_name,
                                       const eprosima::fastdds::dds::TypeSupport& type);

 private:
  TopicNames names_;
  std::string profiles_file_;
  int domain_id_ = 0;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;  // by DDS topic name
};

}  // namespace evrace::core
