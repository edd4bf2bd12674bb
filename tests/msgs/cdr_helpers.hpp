#pragma once
// Serialise/deserialise a generated type through its fastddsgen PubSubType, exactly as a
// DataWriter/DataReader does (payload = 4-byte encapsulation header + CDR body).

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <fastdds/rtps/common/SerializedPayload.h>

namespace evrace::msgs::test {

template <class PubSub, class T>
std::vector<std::uint8_t> serialize(const T& msg)
{
  PubSub type;
  T copy = msg;  // the TopicDataType API takes non-const void*
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&copy)());
  if (!type.serialize(&copy, &payload)) {
    throw std::runtime_error(std::string("serialize failed for ") + type.getName());
  }
  return {payload.data, payload.data + payload.length};
}

// False when the PubSubType rejects the bytes (e.g. truncated).
template <class PubSub, class T>
bool deserialize(const std::vector<std::uint8_t>& bytes, T& out)
{
  PubSub type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(bytes.size()));
  std::copy(bytes.begin(), bytes.end(), payload.data);
  payload.length = static_cast<std::uint32_t>(bytes.size());
  return type.deserialize(&payload, &out);
}

}  // namespace evrace::msgs::test
