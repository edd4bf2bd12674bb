#include "demo_viewer.hpp"

#include <algorithm>

#include "evrace/core/clock.hpp"
#include "evrace/core/time_msg.hpp"
#include "evrace/detector/detection_message.hpp"

namespace evrace::tools::demo {

DemoViewer::DemoViewer(const Options& options) : keep_events_(options.keep_events) {
  participant_ = std::make_unique<core::Participant>(options.participant);
  events_sub_ = std::make_unique<core::Subscriber<event_camera_msgs::msg::EventPacketPubSubType>>(
      *participant_, options.events_topic,
      [this](const event_camera_msgs::msg::EventPacket& msg) { on_packet(msg); },
      core::profiles::sensor_reader);
  detections_sub_ = std::make_unique<core::Subscriber<vision_msgs::msg::Detection2DArrayPubSubType>>(
      *participant_, options.detections_topic,
      [this](const vision_msgs::msg::Detection2DArray& msg) { on_detections(msg); },
      core::profiles::default_reader);
}

bool DemoViewer::wait_for_matched(std::chrono::milliseconds timeout) const {
  return events_sub_->wait_for_matched(1, timeout) && detections_sub_->wait_for_matched(1, timeout);
}

namespace {
constexpr size_t kKeepArrivals = 20'000;  // 20 s of 1 ms packets
}  // namespace

void DemoViewer::on_packet(const event_camera_msgs::msg::EventPacket& msg) {
  const int64_t receive_ns = core::now_ns();
  std::lock_guard lock(mutex_);
  const uint64_t seq = msg.seq();
  if (have_seq_ && seq > last_seq_ + 1) totals_.lost_packets += seq - last_seq_ - 1;
  have_seq_ = true;
  last_seq_ = seq;
  ++totals_.packets;
  totals_.resolution = {msg.width(), msg.height()};
  auto it = decoders_.find(msg.encoding());
  if (it == decoders_.end()) {
    const auto encoding = events::parse_encoding(msg.encoding());
    if (!encoding) return;  // the detector counts unknown encodings; nothing to draw here
    it = decoders_.emplace(msg.encoding(), events::make_decoder(*encoding, totals_.resolution)).first;
  }
  scratch_.clear();
  const events::DecodeStats s = it->second->decode(msg.events(), msg.time_base(), scratch_);
  totals_.decode_drops += s.out_of_range + s.bad_words + s.time_backwards;
  totals_.events += scratch_.size();
  if (scratch_.empty()) return;
  // The driver stamps a packet with the host time of its first event (the detector's rule too).
  if (!host_offset_ns_) host_offset_ns_ = core::from_time_msg(msg.header().stamp()) - scratch_.front().t_ns;
  arrivals_.push_back({scratch_.back().t_ns, receive_ns});
  if (arrivals_.size() > kKeepArrivals) arrivals_.pop_front();
  const size_t n = std::min(scratch_.size(), keep_events_);
  recent_.insert(recent_.end(), scratch_.end() - static_cast<std::ptrdiff_t>(n), scratch_.end());
  if (recent_.size() > keep_events_) {
    recent_.erase(recent_.begin(), recent_.begin() + static_cast<std::ptrdiff_t>(recent_.size() - keep_events_));
  }
}

void DemoViewer::on_detections(const vision_msgs::msg::Detection2DArray& msg) {
  DetectionSample sample;
  sample.receive_ns = core::now_ns();
  sample.stamp_ns = core::from_time_msg(msg.header().stamp());
  sample.detections = detector::read_detection_array(msg);
  std::lock_guard lock(mutex_);
  ++totals_.detection_messages;
  pending_.push_back(std::move(sample));
}

std::vector<DetectionSample> DemoViewer::take_detections() {
  std::lock_guard lock(mutex_);
  std::vector<DetectionSample> out;
  out.swap(pending_);
  return out;
}

std::optional<int64_t> DemoViewer::host_offset_ns() const {
  std::lock_guard lock(mutex_);
  return host_offset_ns_;
}

std::vector<events::Event> DemoViewer::events_before(int64_t t_end_ns, size_t count) const {
  std::lock_guard lock(mutex_);
  const auto end = std::upper_bound(recent_.begin(), recent_.end(), t_end_ns,
                                    [](int64_t t, const events::Event& e) { return t < e.t_ns; });
  const auto available = static_cast<size_t>(end - recent_.begin());
  const auto begin = end - static_cast<std::ptrdiff_t>(std::min(available, count));
  return std::vector<events::Event>(begin, end);
}

std::optional<int64_t> DemoViewer::window_start(int64_t t_end_ns, size_t count) const {
  std::lock_guard lock(mutex_);
  const auto end = std::upper_bound(recent_.begin(), recent_.end(), t_end_ns,
                                    [](int64_t t, const events::Event& e) { return t < e.t_ns; });
  if (count == 0 || static_cast<size_t>(end - recent_.begin()) < count) return std::nullopt;
  return (end - static_cast<std::ptrdiff_t>(count))->t_ns;
}

std::optional<int64_t> DemoViewer::received_at(int64_t t_ns) const {
  std::lock_guard lock(mutex_);
  const auto it = std::lower_bound(arrivals_.begin(), arrivals_.end(), t_ns,
                                   [](const PacketArrival& a, int64_t t) { return a.last_t_ns < t; });
  if (it == arrivals_.end() || (it == arrivals_.begin() && arrivals_.size() == kKeepArrivals)) return std::nullopt;
  return it->receive_ns;
}

ViewerTotals DemoViewer::totals() const {
  std::lock_guard lock(mutex_);
  return totals_;
}

}  // namespace evrace::tools::demo
