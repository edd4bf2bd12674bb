#pragma once
// The viewer participant of `evrace demo` (what a ground-station tool such as Foxglove would be):
// subscribes the detections and the events. Its DDS listeners only hand data over: packets are
// decoded into a bounded ring of recent events (to draw the windows), detection messages are
// queued; the demo's main thread takes both.

#include <chrono>
#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "event_camera_msgs/msg/EventPacketPubSubTypes.h"
#include "evrace/core/interfaces.hpp"
#include "evrace/core/participant.hpp"
#include "evrace/core/subscriber.hpp"
#include "evrace/detector/window_inference.hpp"
#include "evrace/events/codec.hpp"
#include "vision_msgs/msg/Detection2DArrayPubSubTypes.h"

namespace evrace::tools::demo {

// One Detection2DArray as the viewer received it.
struct DetectionSample {
  int64_t stamp_ns = 0;    // header.stamp: host time of the window's last event
  int64_t receive_ns = 0;  // system clock at reception (same host: latency = receive - stamp)
  std::vector<detector::SensorDetection> detections;  // by decreasing score
};

struct ViewerTotals {
  uint64_t packets = 0;
  uint64_t events = 0;
  uint64_t lost_packets = 0;  // seq gaps
  uint64_t decode_drops = 0;
  uint64_t detection_messages = 0;
  events::Resolution resolution;
};

class DemoViewer {
 public:
  struct Options {
    core::ParticipantOptions participant;
    std::string events_topic{core::topics::kEvents};
    std::string detections_topic{core::topics::kDetections};
    size_t keep_events = 1'000'000;  // ring of recent events (must cover the detector's latency)
  };

  explicit DemoViewer(const Options& options);
  DemoViewer(const DemoViewer&) = delete;
  DemoViewer& operator=(const DemoViewer&) = delete;

  bool wait_for_matched(std::chrono::milliseconds timeout) const;
  // Detection messages received since the last call, in reception order.
  std::vector<DetectionSample> take_detections();
  // header.stamp - sensor time of the stream (from the first decoded packet); nullopt before.
  std::optional<int64_t> host_offset_ns() const;
  // The last `count` events with t_ns <= t_end_ns still in the ring (fewer if it holds fewer).
  std::vector<events::Event> events_before(int64_t t_end_ns, size_t count) const;
  // The time of the first of the `count` events ending at t_end_ns (a window's first event);
  // nullopt when the ring no longer holds them all.
  std::optional<int64_t> window_start(int64_t t_end_ns, size_t count) const;
  ViewerTotals totals() const;
  // When the viewer received the packet holding the event at sensor time t_ns (the first packet
  // whose last event is at or after it); nullopt when it is older than the kept packets.
  std::optional<int64_t> received_at(int64_t t_ns) const;

  const std::string& events_profile() const { return events_sub_->profile(); }
  const std::string& detections_profile() const { return detections_sub_->profile(); }
  const std::string& events_topic() const { return events_sub_->topic(); }
  const std::string& detections_topic() const { return detections_sub_->topic(); }

 private:
  void on_packet(const event_camera_msgs::msg::EventPacket& msg);
  void on_detections(const vision_msgs::msg::Detection2DArray& msg);

  size_t keep_events_;
  mutable std::mutex mutex_;
  std::map<std::string, std::unique_ptr<events::PacketDecoder>> decoders_;
  std::vector<events::Event> scratch_;
  std::deque<events::Event> recent_;
  struct PacketArrival {
    int64_t last_t_ns;
    int64_t receive_ns;
  };
  std::deque<PacketArrival> arrivals_;  // the most recent packets (bounded)
  std::optional<int64_t> host_offset_ns_;
  bool have_seq_ = false;
  uint64_t last_seq_ = 0;
  ViewerTotals totals_;
  std::vector<DetectionSample> pending_;

  // Declared last: the readers go first on destruction, before the state their listeners use.
  std::unique_ptr<core::Participant> participant_;
  std::unique_ptr<core::Subscriber<event_camera_msgs::msg::EventPacketPubSubType>> events_sub_;
  std::unique_ptr<core::Subscriber<vision_msgs::msg::Detection2DArrayPubSubType>> detections_sub_;
};

}  // namespace evrace::tools::demo
