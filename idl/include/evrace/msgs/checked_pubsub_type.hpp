#pragma once
// A generated PubSubType whose deserialize() never throws. fastddsgen 2.3's deserialize catches
// only NotEnoughMemoryException (truncation); a corrupt payload (a bool byte other than 0/1, an
// unknown encapsulation header) throws eprosima::fastcdr::exception::BadParamException out of
// DataReader::take(). Registering CheckedPubSubType<T> instead turns that into a rejected
// sample (deserialize returns false), which Fast DDS skips; the type name is unchanged.
//
//   eprosima::fastdds::dds::TypeSupport type(
//       new evrace::msgs::CheckedPubSubType<event_camera_msgs::msg::EventPacketPubSubType>());

#include <fastcdr/exceptions/Exception.h>
#include <fastdds/rtps/common/SerializedPayload.h>

namespace evrace::msgs {

template <class PubSub>
class CheckedPubSubType : public PubSub {
 public:
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override
  {
    try {
      return PubSub::deserialize(payload, data);
    } catch (const eprosima::fastcdr::exception::Exception&) {
      return false;
    }
  }
};

}  // namespace evrace::msgs
