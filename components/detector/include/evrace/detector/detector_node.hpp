#pragma once
// The detector as a DDS node: subscribes event_camera_msgs/EventPacket (config.input_topic,
// default /event_camera/events, QoS profile named after the topic, else the sensor reader
// profile) and publishes vision_msgs/Detection2DArray (config.output_topic, default
// /detector/detections, profile named after the topic, else evrace_default_writer: RELIABLE
// KEEP_LAST 10) plus /diagnostics.
//
// Threads: the DDS listener only decodes and cuts windows (PacketIntake) and hands each completed
// window to a LatestWindowQueue; one inference thread takes the newest window, runs it and
// publishes. Windows replaced while the inference thread was busy are dropped and counted
// (latest wins); with reset_on_drop the state restarts after a drop (default: it carries over).

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "event_camera_msgs/msg/EventPacketPubSubTypes.h"
#include "evrace/core/diagnostics.hpp"
#include "evrace/core/participant.hpp"
#include "evrace/core/publisher.hpp"
#include "evrace/core/stats.hpp"
#include "evrace/core/subscriber.hpp"
#include "evrace/detector/detector_config.hpp"
#include "evrace/detector/detector_model.hpp"
#include "evrace/detector/latest_window_queue.hpp"
#include "evrace/detector/packet_intake.hpp"
#include "evrace/detector/window_inference.hpp"
#include "vision_msgs/msg/Detection2DArrayPubSubTypes.h"

namespace evrace::detector {

struct DetectorNodeOptions {
  core::ParticipantOptions participant = default_participant();
  std::string input_fallback_profile = core::profiles::sensor_reader;
  std::string output_fallback_profile = core::profiles::default_writer;
  core::QosLookup lookup = core::QosLookup::topic_then_fallback;
  bool diagnostics = true;

  static core::ParticipantOptions default_participant() {
    core::ParticipantOptions p;
    p.node_name = "detector";
    return p;
  }
};

struct DetectorNodeCounters {
  IntakeCounters intake;
  uint64_t windows_completed = 0;  // windows cut from the stream
  uint64_t processed = 0;          // windows run through the network and published
  uint64_t dropped = 0;            // windows skipped (latest wins)
  uint64_t sequence_resets = 0;    // state resets: seq gaps/restarts, time jumps, resolution, drops
  uint64_t detections = 0;         // boxes published
  uint64_t publish_failures = 0;
  uint64_t inference_errors = 0;   // windows that could not be run (e.g. sensor does not fit)
  uint64_t intake_errors = 0;      // packets whose handling threw (logged once)
};

class DetectorNode {
 public:
  using EventPacketPubSub = event_camera_msgs::msg::EventPacketPubSubType;
  using DetectionsPubSub = vision_msgs::msg::Detection2DArrayPubSubType;

  // Construction is configuration: participant, reader, writer, diagnostics. Throws on bad
  // settings. The subscription is created by start() (nothing is decoded before).
  DetectorNode(const DetectorConfig& config, std::unique_ptr<DetectorModel> model,
               DetectorNodeOptions options = {});
  ~DetectorNode();
  DetectorNode(const DetectorNode&) = delete;
  DetectorNode& operator=(const DetectorNode&) = delete;

  void start();
  void stop();  // idempotent; joins the inference thread

  DetectorNodeCounters counters() const;
  // Latency from window completion (last event decoded) to publish, per status window / whole run.
  core::StatsSnapshot take_latency_window();
  // Over the whole run (call once, at the end): window completion -> published (queue and
  // inference), and the window's last event (its stamp, the source's clock) -> completion (the
  // source's own lag and the transport).
  core::StatsSnapshot total_latency() { return total_latency_.take(); }
  core::StatsSnapshot total_input_latency() { return input_latency_.take(); }
  int matched_publishers() const { return subscriber_ ? subscriber_->matched() : 0; }
  int matched_subscribers() const { return publisher_->matched(); }
  bool wait_for_matched_subscribers(int count, std::chrono::milliseconds timeout) const {
    return publisher_->wait_for_matched(count, timeout);
  }
  const std::string& input_topic() const { return input_topic_; }
  const std::string& output_topic() const { return publisher_->topic(); }
  const DetectorModel& model() const { return *model_; }
  core::Participant& participant() { return *participant_; }

 private:
  void on_packet(const event_camera_msgs::msg::EventPacket& msg);
  void run();

  DetectorConfig config_;
  DetectorNodeOptions options_;
  std::unique_ptr<DetectorModel> model_;
  WindowInference inference_;
  std::unique_ptr<core::Participant> participant_;
  std::unique_ptr<core::Publisher<DetectionsPubSub>> publisher_;
  std::unique_ptr<core::Subscriber<EventPacketPubSub>> subscriber_;
  std::string input_topic_;
  core::RateLatencyStats latency_;        // diagnostics stream "windows"
  core::RateLatencyStats status_latency_;  // the same, for the status line
  core::RateLatencyStats total_latency_;   // the same, over the run
  core::RateLatencyStats input_latency_;   // stamp (system clock) -> window completed
  std::unique_ptr<core::DiagnosticsPublisher> diagnostics_;

  mutable std::mutex intake_mutex_;
  PacketIntake intake_;
  std::vector<WindowJob> jobs_;  // listener scratch
  LatestWindowQueue queue_;

  std::atomic<uint64_t> processed_{0};
  std::atomic<uint64_t> detections_{0};
  std::atomic<uint64_t> publish_failures_{0};
  std::atomic<uint64_t> inference_errors_{0};
  std::atomic<uint64_t> intake_errors_{0};
  std::atomic<uint64_t> drop_resets_{0};
  std::atomic<bool> stop_{false};
  std::thread worker_;
  vision_msgs::msg::Detection2DArray message_;
};

}  // namespace evrace::detector
