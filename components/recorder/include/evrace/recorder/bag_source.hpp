#pragma once
// The player as a driver source: the events of one EventPacket topic of a bag (any encoding evrace
// decodes: evt3, mono, libcaer; event_array_msgs/msg/EventArray too), in bag order, for consumers
// that take a driver::EventSource (e.g. a detector reading a bag directly, without DDS).

#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "evrace/bag/bag_reader.hpp"
#include "evrace/core/interfaces.hpp"
#include "evrace/core/param_table.hpp"
#include "evrace/driver/event_source.hpp"
#include "evrace/events/codec.hpp"

namespace evrace::recorder {

class BagSource : public driver::EventSource {
 public:
  // topic "": the first EventPacket/EventArray topic of the bag. Throws bag::BagError naming the
  // bag when there is no such topic, or when its first packet has an encoding evrace cannot decode.
  explicit BagSource(const std::filesystem::path& bag, const std::string& topic = "");

  events::Resolution resolution() const override { return resolution_; }
  bool read(std::vector<events::Event>& out, size_t max_events) override;
  void rewind() override;
  std::string name() const override;
  uint64_t skipped_events() const override { return skipped_; }

  const std::string& topic() const { return topic_; }
  uint64_t packets() const { return packets_; }

 private:
  bool next_packet();  // decodes the next packet of the topic into pending_

  std::filesystem::path path_;
  std::string topic_;
  std::unique_ptr<bag::BagReader> reader_;
  std::unique_ptr<events::PacketDecoder> decoder_;
  std::string encoding_;
  events::Resolution resolution_;
  std::vector<events::Event> pending_;
  size_t pending_pos_ = 0;
  uint64_t packets_ = 0;
  uint64_t skipped_ = 0;
};

// The source's own keys in the driver's params file ("bag.topic"), registered as its params
// section so that the driver does not know them. The driver's `file` names the bag.
struct BagSourceParams {
  std::string topic{core::topics::kEvents};  // EventPacket/EventArray topic played; "" = the first
};
// bag.topic must be "" or a ROS name with a leading '/' (the registered section checks it).
const core::ParamTable<BagSourceParams>& bag_source_param_table();

// Registers BagSource as the driver's source "bag" with its params section (file = the bag,
// bag.topic = its topic). The driver library cannot do this itself: the recorder links the
// driver, not the other way round.
void register_bag_source();

}  // namespace evrace::recorder
