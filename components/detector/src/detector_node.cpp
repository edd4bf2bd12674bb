#include "evrace/detector/detector_node.hpp"

#include "evrace/core/clock.hpp"
#include "evrace/core/logging.hpp"
#include "evrace/detector/detection_message.hpp"
#include "evrace/detector/detection_pipeline.hpp"

namespace evrace::detector {

namespace {
const core::Logger& logger() {
  static const core::Logger log("detector");
  return log;
}
}  // namespace

DetectorNode::DetectorNode(const DetectorConfig& config, std::unique_ptr<DetectorModel> model,
                           DetectorNodeOptions options)
    : config_(resolve_config(config, *model)),
      options_(std::move(options)),
      model_(std::move(model)),
      inference_(*model_, config_.mapping_mode(), decode_options(config_, config_.confidence_threshold)),
      intake_(config_.window_events, config_.max_gap_ns()),
      queue_(config_.reset_on_drop, config_.window_queue == "lossless") {
  participant_ = std::make_unique<core::Participant>(options_.participant);
  publisher_ = std::make_unique<core::Publisher<DetectionsPubSub>>(
      *participant_, config_.output_topic, options_.output_fallback_profile, options_.lookup);
  input_topic_ = participant_->names().resolve(config_.input_topic);
  if (options_.diagnostics) {
    diagnostics_ = std::make_unique<core::DiagnosticsPublisher>(
        *participant_, "evrace_detector",
        std::chrono::milliseconds(static_cast<long>(config_.diagnostics_period_s * 1000.0)));
    core::HealthThresholds thresholds;
    thresholds.drops_warn = 1;
    diagnostics_->add("windows", latency_, thresholds);
  }
}

DetectorNode::~DetectorNode() { stop(); }

void DetectorNode::start() {
  if (worker_.joinable() || stop_.load()) return;  // running, or stopped for good
  if (diagnostics_) diagnostics_->start();
  worker_ = std::thread([this] { run(); });
  subscriber_ = std::make_unique<core::Subscriber<EventPacketPubSub>>(
      *participant_, config_.input_topic,
      [this](const event_camera_msgs::msg::EventPacket& msg) {
        // An exception must not reach the middleware's receive thread: count and report it.
        try {
          on_packet(msg);
        } catch (const std::exception& e) {
          if (intake_errors_.fetch_add(1) == 0) logger().error("packet seq {}: {}", msg.seq(), e.what());
          latency_.add_drop("intake_error");
        }
      },
      options_.input_fallback_profile, options_.lookup);
}

void DetectorNode::stop() {
  stop_.store(true);
  queue_.close();       // first: wakes a listener waiting in a lossless put()
  subscriber_.reset();  // no more listener calls after this
  if (worker_.joinable()) worker_.join();
  if (diagnostics_) diagnostics_->stop();
}

void DetectorNode::on_packet(const event_camera_msgs::msg::EventPacket& msg) {
  std::lock_guard lock(intake_mutex_);
  jobs_.clear();
  const uint64_t gaps = intake_.counters().seq_gaps;
  const uint64_t unknown = intake_.counters().unknown_encoding;
  intake_.on_packet(msg, jobs_);
  if (intake_.counters().seq_gaps > gaps) latency_.add_drop("lost_packets", intake_.counters().seq_gaps - gaps);
  if (intake_.counters().unknown_encoding > unknown) latency_.add_drop("unknown_encoding");
  const int64_t now = core::monotonic_ns();
  const int64_t wall_now = core::now_ns();
  for (WindowJob& job : jobs_) {
    job.completed_ns = now;
    input_latency_.record(wall_now - job.stamp_ns, 1);
    const uint64_t dropped = queue_.dropped();
    queue_.put(std::move(job));
    if (queue_.dropped() > dropped) {
      latency_.add_drop("windows_latest_wins");
      if (config_.reset_on_drop) drop_resets_.fetch_add(1);
    }
  }
}

void DetectorNode::run() {
  while (!stop_.load()) {
    std::optional<WindowJob> job = queue_.take(std::chrono::milliseconds(100));
    if (!job) continue;
    try {
      const WindowResult result = inference_.run(*job);
      fill_detection_array(result, job->frame_id, message_);
      if (!publisher_->publish(message_)) {
        publish_failures_.fetch_add(1);
        latency_.add_drop("publish_failed");
      }
      const int64_t latency = core::monotonic_ns() - job->completed_ns;
      latency_.record(latency, result.detections.size());
      status_latency_.record(latency, result.detections.size());
      total_latency_.record(latency, result.detections.size());
      processed_.fetch_add(1);
      detections_.fetch_add(result.detections.size());
    } catch (const std::exception& e) {
      // Hot loop: count and report, never stop the node (STYLE habit 7).
      if (inference_errors_.fetch_add(1) == 0) logger().error("window {}: {}", job->index, e.what());
      latency_.add_drop("inference_error");
    }
  }
}

DetectorNodeCounters DetectorNode::counters() const {
  DetectorNodeCounters c;
  {
    std::lock_guard lock(intake_mutex_);
    c.intake = intake_.counters();
    c.windows_completed = intake_.assembler().windows;
    c.sequence_resets = intake_.sequence_breaks();
  }
  c.processed = processed_.load();
  c.dropped = queue_.dropped();
  c.sequence_resets += drop_resets_.load();
  c.detections = detections_.load();
  c.publish_failures = publish_failures_.load();
  c.inference_errors = inference_errors_.load();
  c.intake_errors = intake_errors_.load();
  return c;
}

core::StatsSnapshot DetectorNode::take_latency_window() { return status_latency_.take(); }

}  // namespace evrace::detector
