#include "evrace/core/subscriber.hpp"

#include <fastrtps/attributes/SubscriberAttributes.h>
#include <fastrtps/xmlparser/XMLProfileManager.h>
#include <fmt/core.h>

#include <fastdds/dds/core/status/SubscriptionMatchedStatus.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include "evrace/core/clock.hpp"
#include "evrace/core/logging.hpp"
#include "wait_for_matched.hpp"

namespace evrace::core::detail {

namespace dds = eprosima::fastdds::dds;
using eprosima::fastrtps::xmlparser::XMLP_ret;
using eprosima::fastrtps::xmlparser::XMLProfileManager;

namespace {

bool has_reader_profile(const std::string& name) {
  eprosima::fastrtps::SubscriberAttributes unused;
  return XMLProfileManager::fillSubscriberAttributes(name, unused, false) == XMLP_ret::XML_OK;
}

}  // namespace

void CountingReaderListener::on_sample_lost(dds::DataReader*, const dds::SampleLostStatus& status) {
  lost.store(static_cast<std::uint64_t>(status.total_count), std::memory_order_relaxed);
}

void CountingReaderListener::on_sample_rejected(dds::DataReader*,
                                                const dds::SampleRejectedStatus& status) {
  rejected.store(status.total_count, std::memory_order_relaxed);
}

void CountingReaderListener::on_requested_incompatible_qos(
    dds::DataReader*, const dds::RequestedIncompatibleQosStatus& status) {
  incompatible_qos.store(status.total_count, std::memory_order_relaxed);
  Logger("dds").warn("reader on {} found a writer with incompatible QoS (policy id {})", ros_name,
                     status.last_policy_id);
}

void CountingReaderListener::on_requested_deadline_missed(dds::DataReader*,
                                                          const dds::RequestedDeadlineMissedStatus& status) {
  const auto total = static_cast<std::uint64_t>(status.total_count);
  deadline_missed.store(total, std::memory_order_relaxed);
  if (hooks.deadline_missed) hooks.deadline_missed(total);
}

SampleMeta sample_meta(const dds::SampleInfo& info) {
  SampleMeta meta;
  meta.source_timestamp_ns = info.source_timestamp.to_ns();
  meta.reception_timestamp_ns = info.reception_timestamp.to_ns();
  if (meta.reception_timestamp_ns == 0) meta.reception_timestamp_ns = now_ns();
  return meta;
}

ReaderEndpoint::ReaderEndpoint(Participant& p, std::string_view topic, const dds::TypeSupport& type,
                               std::string_view fallback_profile, QosLookup lookup,
                               CountingReaderListener* listener)
    : participant(p), ros_name(p.names().resolve(topic)) {
  profile = (lookup == QosLookup::topic_then_fallback && has_reader_profile(ros_name))
                ? ros_name
                : std::string(fallback_profile);
  dds::DataReaderQos qos;
  if (p.dds_subscriber()->get_datareader_qos_from_profile(profile, qos) !=
      ReturnCode_t::RETCODE_OK) {
    throw DdsError(fmt::format("{}: no data_reader profile '{}' (for topic {})", p.profiles_file(),
                               profile, ros_name));
  }
  listener->ros_name = ros_name;
  dds::Topic* t = p.topic(ros_name, type);
  reader = p.dds_subscriber()->create_datareader(t, qos, listener);
  if (reader == nullptr) {
    throw DdsError(fmt::format("cannot create DataReader on {} with profile '{}' of {}", ros_name,
                               profile, p.profiles_file()));
  }
}

ReaderEndpoint::~ReaderEndpoint() {
  reader->set_listener(nullptr);
  participant.dds_subscriber()->delete_datareader(reader);
}

int ReaderEndpoint::matched() const {
  dds::SubscriptionMatchedStatus status;
  reader->get_subscription_matched_status(status);
  return status.current_count;
}

bool ReaderEndpoint::wait_for_matched(int count, std::chrono::milliseconds timeout) const {
  return wait_for_matched_count([this] { return matched(); }, count, timeout);
}

}  // namespace evrace::core::detail
