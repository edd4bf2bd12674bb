#include "evrace/core/participant.hpp"

#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <fmt/core.h>
#include <tinyxml2.h>

#include <charconv>
#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <filesystem>
#include <fstream>
#include <set>

namespace evrace::core {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::xmlparser::XMLProfileManager;

namespace {

std::mutex g_profiles_mutex;
std::set<std::string> g_loaded_profiles;  // canonical paths already handed to Fast DDS

}  // namespace

void load_qos_profiles(const std::string& path) {
  std::error_code ec;
  const auto canonical = std::filesystem::weakly_canonical(path, ec).string();
  std::lock_guard lock(g_profiles_mutex);
  if (g_loaded_profiles.count(canonical) != 0) return;
  if (!std::ifstream(path)) throw DdsError(fmt::format("{}: cannot open QoS profiles file", path));
  // Fast DDS reports only "error"; tinyxml2 (its parser) gives the line of a syntax error.
  tinyxml2::XMLDocument doc;
  if (doc.LoadFile(path.c_str()) != tinyxml2::XML_SUCCESS) {
    throw DdsError(fmt::format("{}:{}: malformed XML in QoS profiles file: {}", path,
                               doc.ErrorLineNum(), doc.ErrorStr() ? doc.ErrorStr() : "?"));
  }
  if (dds::DomainParticipantFactory::get_instance()->load_XML_profiles_file(path) !=
      ReturnCode_t::RETCODE_OK) {
    throw DdsError(fmt::format(
        "{}: Fast DDS rejected the QoS profiles file (unknown element or value, or a profile "
        "name defined twice; Fast DDS's log above names it)",
        path));
  }
  g_loaded_profiles.insert(canonical);
}

std::string default_qos_profiles_file() {
  if (const char* env = std::getenv("FASTRTPS_DEFAULT_PROFILES_FILE"); env != nullptr && *env) {
    return env;
  }
  const std::string local = "params/qos/evrace_qos.xml";
  if (std::filesystem::exists(local)) return local;
  return EVRACE_SOURCE_QOS_FILE;  // compile definition: the file in this source tree
}

void set_intraprocess_delivery(bool enabled) {
  eprosima::fastrtps::LibrarySettingsAttributes settings = XMLProfileManager::library_settings();
  settings.intraprocess_delivery =
      enabled ? eprosima::fastrtps::INTRAPROCESS_FULL : eprosima::fastrtps::INTRAPROCESS_OFF;
  XMLProfileManager::library_settings(settings);
}

int ros_domain_id() {
  const char* env = std::getenv("ROS_DOMAIN_ID");
  if (env == nullptr || *env == '\0') return 0;
  const std::string_view text(env);
  int id = -1;
  auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), id);
  if (ec != std::errc() || ptr != text.data() + text.size() || id < 0 || id > 232) {
    throw DdsError(fmt::format("ROS_DOMAIN_ID = '{}' is not an integer in [0, 232]", text));
  }
  return id;
}

Participant::Participant(ParticipantOptions options)
    : names_(options.node_name, options.ns, options.remaps),
      profiles_file_(options.profiles_file.empty() ? default_qos_profiles_file()
                                                   : options.profiles_file),
      domain_id_(options.domain_id ? *options.domain_id : ros_domain_id()) {
  load_qos_profiles(profiles_file_);
  auto* factory = dds::DomainParticipantFactory::get_instance();
  dds::DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(options.participant_profile, qos) !=
      ReturnCode_t::RETCODE_OK) {
    throw DdsError(fmt::format("{}: no participant profile '{}'", profiles_file_,
                               options.participant_profile));
  }
  qos.name(names_.node_name());
  participant_ = factory->create_participant(static_cast<dds::DomainId_t>(domain_id_), qos,
                                             options.listener, options.listener_mask);
  if (participant_ == nullptr) {
    throw DdsError(
        fmt::format("cannot create DDS participant '{}' on domain {} (profile '{}' of {})",
                    names_.node_name(), domain_id_, options.participant_profile, profiles_file_));
  }
  publisher_ = participant_->create_publisher(dds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(dds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    participant_->delete_contained_entities();
    factory->delete_participant(participant_);
    throw DdsError(
        fmt::format("cannot create DDS publisher/subscriber for '{}'", names_.node_name()));
  }
}

Participant::~Participant() {
  participant_->delete_contained_entities();
  dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

dds::Topic* Participant::topic(const std::string& ros_name, const dds::TypeSupport& type) {
  const std::string dds_name = to_dds_topic(ros_name);
  const std::string type_name = type.get_type_name();
  std::lock_guard lock(mutex_);
  if (auto it = topics_.find(dds_name); it != topics_.end()) {
    if (it->second->get_type_name() != type_name) {
      throw DdsError(fmt::format("topic {} already has type {}, not {}", ros_name,
                                 it->second->get_type_name(), type_name));
    }
    return it->second;
  }
  if (participant_->find_type(type_name).empty()) {
    dds::TypeSupport copy = type;
    if (copy.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
      throw DdsError(fmt::format("cannot register DDS type {}", type_name));
    }
  }
  dds::Topic* t = participant_->create_topic(dds_name, type_name, dds::TOPIC_QOS_DEFAULT);
  if (t == nullptr) {
    throw DdsError(fmt::format("cannot create DDS topic {} ({})", dds_name, type_name));
  }
  topics_.emplace(dds_name, t);
  return t;
}

}  // namespace evrace::core
