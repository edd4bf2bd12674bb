#pragma once
// The driver as a DDS node: publishes event_camera_msgs/EventPacket on the configured topic
// (default /event_camera/events, DDS rt/event_camera/events) with QoS from the XML profile named
// after the topic (else the sensor profile: BEST_EFFORT KEEP_LAST), and diagnostics on /diagnostics.
//
// Construction is configuration (participant, writer, source, packetizer): it throws on any bad
// setting. start() launches the one worker thread; stop() is idempotent and joins it.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <exception>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "event_camera_msgs/msg/EventPacketPubSubTypes.h"
#include "evrace/core/diagnostics.hpp"
#include "evrace/core/participant.hpp"
#include "evrace/core/publisher.hpp"
#include "evrace/core/stats.hpp"
#include "evrace/driver/clock.hpp"
#include "evrace/driver/driver_loop.hpp"
#include "evrace/driver/driver_params.hpp"
#include "evrace/driver/event_source.hpp"
#include "evrace/driver/packet_message.hpp"

namespace evrace::driver {

struct DriverNodeOptions {
  core::ParticipantOptions participant = default_participant();
  std::string fallback_profile = core::profiles::sensor_writer;
  core::QosLookup lookup = core::QosLookup::topic_then_fallback;
  bool diagnostics = true;  // publish /diagnostics

  static core::ParticipantOptions default_participant() {
    core::ParticipantOptions p;
    p.node_name = "driver";
    return p;
  }
};

class DriverNode {
 public:
  using EventPacketPubSub = event_camera_msgs::msg::EventPacketPubSubType;

  // source: null = make_source(params). clock: null = the system clock.
  DriverNode(const DriverParams& params, std::unique_ptr<EventSource> source = nullptr,
             DriverNodeOptions options = {}, Clock* clock = nullptr);
  ~DriverNode();
  DriverNode(const DriverNode&) = delete;
  DriverNode& operator=(const DriverNode&) = delete;

  void start();
  void stop();  // idempotent; joins the worker
  // True once the source ended (no loop) or the worker failed; see error().
  bool finished() const { return finished_.load(); }
  bool wait_finished(std::chrono::milliseconds timeout) const;
  // The exception that ended the worker (e.g. events::FormatError), or null.
  std::exception_ptr error() const;

  const DriverLoopCounters& counters() const { return loop_->counters(); }
  uint64_t publish_failures() const { return publish_failures_.load(); }
  int matched() const { return publisher_->matched(); }
  bool wait_for_matched(int count, std::chrono::milliseconds timeout) const {
    return publisher_->wait_for_matched(count, timeout);
  }
  // After stop(): waits until every matched reliable reader has acknowledged what was published
  // (true), or the timeout passed (false). Without it the process can end with the last reliable
  // packets still unacknowledged, and a recorder misses them. Best-effort writers return at once.
  bool wait_for_acknowledgments(std::chrono::milliseconds timeout) const;
  const std::string& topic() const { return publisher_->topic(); }      // resolved ROS name
  const std::string& profile() const { return publisher_->profile(); }  // XML profile applied
  const EventSource& source() const { return *source_; }
  const DriverParams& params() const { return params_; }
  core::Participant& participant() { return *participant_; }

 private:
  void run();

  DriverParams params_;
  SystemClock system_clock_;
  Clock* clock_;
  std::unique_ptr<EventSource> source_;
  PacketMeta meta_;
  std::unique_ptr<core::Participant> participant_;
  std::unique_ptr<core::Publisher<EventPacketPubSub>> publisher_;
  std::unique_ptr<DriverLoop> loop_;
  core::RateLatencyStats stats_;  // published packets: count, events, release lateness
  std::unique_ptr<core::DiagnosticsPublisher> diagnostics_;
  event_camera_msgs::msg::EventPacket message_;

  std::atomic<bool> stop_{false};
  std::atomic<bool> finished_{false};
  std::atomic<uint64_t> publish_failures_{0};
  mutable std::mutex error_mutex_;
  std::exception_ptr error_;
  std::thread worker_;
};

}  // namespace evrace::driver
