#include "evrace/recorder/bag_source.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <any>
#include <stdexcept>

#include "event_camera_msgs/msg/EventPacketPubSubTypes.h"
#include "evrace/bag/bag_error.hpp"
#include "evrace/core/params.hpp"
#include "evrace/driver/driver_params.hpp"
#include "evrace/driver/source_registry.hpp"
#include "evrace/msgs/cdr.hpp"

namespace evrace::recorder {

namespace {

bool is_event_type(const std::string& type) {
  return type == "event_camera_msgs/msg/EventPacket" || type == "event_array_msgs/msg/EventArray";
}

}  // namespace

BagSource::BagSource(const std::filesystem::path& bag, const std::string& topic) : path_(bag), topic_(topic) {
  reader_ = bag::open_bag(path_);
  const std::vector<bag::BagTopic> topics = reader_->topics();
  bool found = false;
  for (const bag::BagTopic& t : topics) {
    if ((topic_.empty() && is_event_type(t.type)) || t.name == topic_) {
      if (!is_event_type(t.type)) {
        throw bag::BagError(fmt::format("{}: topic {} has type {}, not an event packet type", path_.string(), t.name, t.type));
      }
      topic_ = t.name;
      found = true;
      break;
    }
  }
  if (!found) {
    throw bag::BagError(fmt::format("{}: no event packet topic{}", path_.string(), topic.empty() ? "" : " " + topic));
  }
  // The first packet gives the sensor size and encoding.
  next_packet();
}

bool BagSource::next_packet() {
  bag::BagMessage msg;
  event_camera_msgs::msg::EventPacket packet;
  while (reader_->next(msg)) {
    if (msg.topic->name != topic_) continue;
    if (!msgs::from_cdr<event_camera_msgs::msg::EventPacketPubSubType>(msg.data, packet)) {
      throw bag::BagError(fmt::format("{}: {} message at {} ns is not a valid EventPacket CDR", path_.string(), topic_,
                                      msg.log_time_ns));
    }
    if (!decoder_) {
      const auto encoding = events::parse_encoding(packet.encoding());
      if (!encoding) {
        throw bag::BagError(fmt::format("{}: {} has encoding '{}' (evrace decodes evt3, mono, libcaer)", path_.string(),
                                        topic_, packet.encoding()));
      }
      encoding_ = packet.encoding();
      resolution_ = {packet.width(), packet.height()};
      decoder_ = events::make_decoder(*encoding, resolution_);
    }
    pending_.clear();
    pending_pos_ = 0;
    const events::DecodeStats stats = decoder_->decode(packet.events(), packet.time_base(), pending_);
    skipped_ += stats.dropped() + stats.bad_words;
    ++packets_;
    return true;
  }
  return false;
}

bool BagSource::read(std::vector<events::Event>& out, size_t max_events) {
  out.clear();
  while (out.size() < max_events) {
    if (pending_pos_ >= pending_.size() && !next_packet()) break;
    const size_t n = std::min(max_events - out.size(), pending_.size() - pending_pos_);
    out.insert(out.end(), pending_.begin() + static_cast<std::ptrdiff_t>(pending_pos_),
               pending_.begin() + static_cast<std::ptrdiff_t>(pending_pos_ + n));
    pending_pos_ += n;
  }
  return !out.empty();
}

void BagSource::rewind() {
  reader_ = bag::open_bag(path_);
  if (decoder_) decoder_->reset();
  pending_.clear();
  pending_pos_ = 0;
}

std::string BagSource::name() const {
  return fmt::format("bag {} topic {} ({} {}x{})", path_.string(), topic_, encoding_, resolution_.width, resolution_.height);
}

const core::ParamTable<BagSourceParams>& bag_source_param_table() {
  static const core::ParamTable<BagSourceParams> table = [] {
    core::ParamTable<BagSourceParams> t("driver");  // a section of the driver's params file
    t.add("bag.topic", &BagSourceParams::topic, "",
          "EventPacket/EventArray topic played (ROS name, leading /); \"\" = the bag's first "
          "event topic");
    return t;
  }();
  return table;
}

void register_bag_source() {
  const auto check = [](const BagSourceParams& own) {
    if (!own.topic.empty() && own.topic.front() != '/') {
      throw std::invalid_argument(fmt::format("bag.topic = '{}' must be a ROS name like "
                                              "/event_camera/events, or \"\" for the bag's first "
                                              "event topic",
                                              own.topic));
    }
  };
  const auto factory = [](const driver::DriverParams& p,
                          const std::any& section) -> std::unique_ptr<driver::EventSource> {
    if (p.file.empty()) {
      throw core::ParamError("source = bag needs a bag: set file (or pass --file BAG)");
    }
    return std::make_unique<BagSource>(p.file, std::any_cast<const BagSourceParams&>(section).topic);
  };
  driver::register_source(
      "bag", factory,
      driver::params_section<BagSourceParams>(bag_source_param_table(),
                                              "a bag played as the event stream (source: bag)", check));
}

}  // namespace evrace::recorder
