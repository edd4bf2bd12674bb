#include "evrace/core/publisher.hpp"

#include <fastrtps/attributes/PublisherAttributes.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <fmt/core.h>

#include <fastdds/dds/core/status/PublicationMatchedStatus.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include "wait_for_matched.hpp"

namespace evrace::core::detail {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::xmlparser::XMLP_ret;
using eprosima::fastrtps::xmlparser::XMLProfileManager;

namespace {

bool has_writer_profile(const std::string& name) {
  eprosima::fastrtps::PublisherAttributes unused;
  return XMLProfileManager::fillPublisherAttributes(name, unused, false) == XMLP_ret::XML_OK;
}

}  // namespace

WriterEndpoint::WriterEndpoint(Participant& p, std::string_view topic, const dds::TypeSupport& type,
                               std::string_view fallback_profile, QosLookup lookup)
    : participant(p), ros_name(p.names().resolve(topic)) {
  profile = (lookup == QosLookup::topic_then_fallback && has_writer_profile(ros_name))
                ? ros_name
                : std::string(fallback_profile);
  dds::DataWriterQos qos;
  if (p.dds_publisher()->get_datawriter_qos_from_profile(profile, qos) !=
      ReturnCode_t::RETCODE_OK) {
    throw DdsError(fmt::format("{}: no data_writer profile '{}' (for topic {})", p.profiles_file(),
                               profile, ros_name));
  }
  dds::Topic* t = p.topic(ros_name, type);
  writer = p.dds_publisher()->create_datawriter(t, qos);
  if (writer == nullptr) {
    throw DdsError(fmt::format("cannot create DataWriter on {} with profile '{}' of {}", ros_name,
                               profile, p.profiles_file()));
  }
}

WriterEndpoint::~WriterEndpoint() { participant.dds_publisher()->delete_datawriter(writer); }

int WriterEndpoint::matched() const {
  dds::PublicationMatchedStatus status;
  writer->get_publication_matched_status(status);
  return status.current_count;
}

bool WriterEndpoint::wait_for_matched(int count, std::chrono::milliseconds timeout) const {
  return wait_for_matched_count([this] { return matched(); }, count, timeout);
}

}  // namespace evrace::core::detail
