#pragma once
// A DDS type that keeps samples as the serialized bytes (encapsulation header included), under any
// type name: the recorder subscribes to types it has never compiled, the player republishes a
// bag's CDR as it was recorded. No deserialize/reserialize, so unknown types record and play too.
// Unkeyed (ROS types are), no TypeObject (Fast DDS 2.9 would then match by type identifier, not name).

#include <cstdint>
#include <fastdds/dds/topic/TopicDataType.hpp>
#include <string>
#include <vector>

namespace evrace::recorder {

struct RawSample {
  std::vector<uint8_t> data;  // CDR with its 4-byte encapsulation header
};

class RawPubSubType : public eprosima::fastdds::dds::TopicDataType {
 public:
  // dds_type_name: "pkg::msg::dds_::T_".
  explicit RawPubSubType(const std::string& dds_type_name);

  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override;
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override;
  std::function<uint32_t()> getSerializedSizeProvider(void* data) override;
  void* createData() override;
  void deleteData(void* data) override;
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle,
              bool force_md5 = false) override;
};

}  // namespace evrace::recorder
