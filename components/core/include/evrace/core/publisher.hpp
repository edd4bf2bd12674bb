#pragma once
// Typed DataWriter for a fastddsgen PubSubType (e.g.
// event_camera_msgs::msg::EventPacketPubSubType). QoS comes from the XML: the data_writer profile
// named after the resolved ROS topic
// ("/event_camera/events"), else `fallback_profile`; no QoS is set in code.

#include <chrono>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <string>
#include <string_view>

#include "evrace/core/participant.hpp"

namespace evrace::core {

namespace detail {
// Non-template half of Publisher: creates/deletes the DataWriter (publisher.cpp).
struct WriterEndpoint {
  WriterEndpoint(Participant& participant, std::string_view topic,
                 const eprosima::fastdds::dds::TypeSupport& type, std::string_view fallback_profile,
                 QosLookup lookup);
  ~WriterEndpoint();
  WriterEndpoint(const WriterEndpoint&) = delete;
  WriterEndpoint& operator=(const WriterEndpoint&) = delete;

  int matched() const;
  bool wait_for_matched(int count, std::chrono::milliseconds timeout) const;

  Participant& participant;
  std::string ros_name;  // resolved
  std::string profile;   // the XML profile that was applied
  eprosima::fastdds::dds::DataWriter* writer = nullptr;
};
}  // namespace detail

template <typename PubSubT>
class Publisher {
 public:
  using Msg = typename PubSubT::type;

  Publisher(Participant& participant, std::string_view topic,
            std::string_view fallback_profile = profiles::default_writer,
            QosLookup lookup = QosLookup::topic_then_fallback)
      : endpoint_(participant, topic, eprosima::fastdds::dds::TypeSupport(new PubSubT()),
                  fallback_profile, lookup) {}

  // False when the sample was not accepted (e.g. a reliable history stayed full past
  // max_blocking_time). A best-effort sample lost on the way still returns true.
  bool publish(const Msg& msg) {
    // Fast DDS takes a non-const pointer but does not modify the sample.
    return endpoint_.writer->write(const_cast<Msg*>(&msg));
  }

  int matched() const { return endpoint_.matched(); }
  bool wait_for_matched(int count, std::chrono::milliseconds timeout) const {
    return endpoint_.wait_for_matched(count, timeout);
  }
  const std::string& topic() const { return endpoint_.ros_name; }
  const std::string& profile() const { return endpoint_.profile; }
  eprosima::fastdds::dds::DataWriter* dds() const { return endpoint_.writer; }

 private:
  detail::WriterEndpoint endpoint_;
};

}  // namespace evrace::core
