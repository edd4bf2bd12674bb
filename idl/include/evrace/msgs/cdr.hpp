#pragma once
// A message to and from its CDR bytes (4-byte encapsulation header + body), exactly as a
// DataWriter puts it on the wire and a bag stores it: for captures and bag readers that handle
// messages without DDS.
//
//   std::vector<uint8_t> bytes = evrace::msgs::to_cdr<px4_msgs::msg::VehicleStatusPubSubType>(msg);
//   if (!evrace::msgs::from_cdr<px4_msgs::msg::VehicleStatusPubSubType>(bytes, msg)) { ... }

#include <fastdds/rtps/common/SerializedPayload.h>

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "evrace/msgs/checked_pubsub_type.hpp"

namespace evrace::msgs {

// Throws std::runtime_error naming the type when the generated code cannot serialise it.
template <class PubSub, class T>
std::vector<uint8_t> to_cdr(const T& msg) {
  PubSub type;
  T copy = msg;  // the TopicDataType API takes a non-const pointer
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&copy)());
  if (!type.serialize(&copy, &payload)) {
    throw std::runtime_error(std::string("cannot serialise ") + type.getName());
  }
  return {payload.data, payload.data + payload.length};
}

// False for bytes that do not decode (truncated or corrupt); never throws (CheckedPubSubType).
template <class PubSub, class T>
bool from_cdr(const std::vector<uint8_t>& bytes, T& out) {
  CheckedPubSubType<PubSub> type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<uint32_t>(bytes.size()));
  std::copy(bytes.begin(), bytes.end(), payload.data);
  payload.length = static_cast<uint32_t>(bytes.size());
  return type.deserialize(&payload, &out);
}

}  // namespace evrace::msgs
