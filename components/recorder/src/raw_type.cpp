#include "evrace/recorder/raw_type.hpp"

#include <cstring>
#include <fastdds/rtps/common/SerializedPayload.h>

namespace evrace::recorder {

namespace rtps = eprosima::fastrtps::rtps;

RawPubSubType::RawPubSubType(const std::string& dds_type_name) {
  setName(dds_type_name.c_str());
  // Initial payload size of the history pools (PREALLOCATED_WITH_REALLOC grows them): small, so
  // a KEEP_ALL 500 history does not preallocate megabytes per sample.
  m_typeSize = 4096;
  m_isGetKeyDefined = false;
  auto_fill_type_object(false);
  auto_fill_type_information(false);
}

bool RawPubSubType::serialize(void* data, rtps::SerializedPayload_t* payload) {
  const auto* sample = static_cast<const RawSample*>(data);
  const size_t size = sample->data.size();
  if (size < 4 || size > payload->max_size) return false;
  std::memcpy(payload->data, sample->data.data(), size);
  payload->length = static_cast<uint32_t>(size);
  // Encapsulation id is bytes 0-1 big-endian (00 01 = CDR_LE); Fast DDS keeps it separately too.
  payload->encapsulation = sample->data[1] == 0x01 ? CDR_LE : CDR_BE;
  return true;
}

bool RawPubSubType::deserialize(rtps::SerializedPayload_t* payload, void* data) {
  auto* sample = static_cast<RawSample*>(data);
  if (payload->length < 4) return false;  // not even an encapsulation header
  sample->data.assign(payload->data, payload->data + payload->length);
  return true;
}

std::function<uint32_t()> RawPubSubType::getSerializedSizeProvider(void* data) {
  const auto* sample = static_cast<const RawSample*>(data);
  return [sample]() { return static_cast<uint32_t>(sample->data.size()); };
}

void* RawPubSubType::createData() { return new RawSample(); }

void RawPubSubType::deleteData(void* data) { delete static_cast<RawSample*>(data); }

bool RawPubSubType::getKey(void*, rtps::InstanceHandle_t*, bool) { return false; }

}  // namespace evrace::recorder
