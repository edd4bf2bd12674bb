#include "evrace/driver/driver_node.hpp"

#include <fastdds/dds/publisher/DataWriter.hpp>

#include "evrace/core/logging.hpp"

namespace evrace::driver {

namespace {
const core::Logger& logger() {
  static const core::Logger log("driver");
  return log;
}
}  // namespace

DriverNode::DriverNode(const DriverParams& params, std::unique_ptr<EventSource> source,
                       DriverNodeOptions options, Clock* clock)
    : params_(params),
      clock_(clock != nullptr ? clock : &system_clock_),
      source_(source ? std::move(source) : make_source(params)) {
  meta_.frame_id = params_.frame_id;
  meta_.encoding = params_.encoding;
  meta_.resolution = source_->resolution();
  // The loop validates packetizer and pacer settings before any DDS entity exists.
  loop_ = std::make_unique<DriverLoop>(*source_, loop_config(params_), *clock_);
  participant_ = std::make_unique<core::Participant>(options.participant);
  publisher_ = std::make_unique<core::Publisher<EventPacketPubSub>>(
      *participant_, params_.topic, options.fallback_profile, options.lookup);
  if (options.diagnostics) {
    diagnostics_ = std::make_unique<core::DiagnosticsPublisher>(
        *participant_, "evrace_driver",
        std::chrono::milliseconds(static_cast<long>(params_.diagnostics_period_s * 1000.0)));
    core::HealthThresholds thresholds;
    thresholds.drops_warn = 1;
    diagnostics_->add("events", stats_, thresholds);
  }
}

DriverNode::~DriverNode() { stop(); }

void DriverNode::start() {
  if (worker_.joinable() || finished_.load()) {
    return;
  }
  if (diagnostics_) {
    diagnostics_->start();
  }
  worker_ = std::thread([this] { run(); });
}

void DriverNode::stop() {
  stop_.store(true);
  if (worker_.joinable()) {
    worker_.join();
  }
  if (diagnostics_) {
    diagnostics_->stop();
  }
}

bool DriverNode::wait_for_acknowledgments(std::chrono::milliseconds timeout) const {
  const auto ms = timeout.count();
  const eprosima::fastrtps::Duration_t d(static_cast<int32_t>(ms / 1000), static_cast<uint32_t>((ms % 1000) * 1'000'000));
  return publisher_->dds()->wait_for_acknowledgments(d) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
}

bool DriverNode::wait_finished(std::chrono::milliseconds timeout) const {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (!finished_.load()) {
    if (std::chrono::steady_clock::now() >= until) {
      return false;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

std::exception_ptr DriverNode::error() const {
  std::lock_guard lock(error_mutex_);
  return error_;
}

void DriverNode::run() {
  uint64_t dropped_seen = 0;
  uint64_t skipped_seen = 0;
  const auto sink = [this, &dropped_seen, &skipped_seen](Packet& packet, int64_t stamp_ns) {
    const uint64_t events = packet.event_count;
    fill_message(packet, stamp_ns, meta_, message_);
    if (!publisher_->publish(message_)) {
      publish_failures_.fetch_add(1);
      stats_.add_drop("publish_failed");
    }
    stats_.record(clock_->now_ns() - stamp_ns, events);
    const uint64_t dropped = loop_->counters().dropped_events.load();
    if (dropped > dropped_seen) {
      stats_.add_drop("source_events", dropped - dropped_seen);
      dropped_seen = dropped;
    }
    const uint64_t skipped = source_->skipped_events();
    if (skipped > skipped_seen) {
      stats_.add_drop("source_skipped", skipped - skipped_seen);
      skipped_seen = skipped;
    }
  };
  try {
    loop_->run(sink, stop_);
  } catch (const std::exception& e) {
    logger().error("{}: {}", source_->name(), e.what());
    std::lock_guard lock(error_mutex_);
    error_ = std::current_exception();
  }
  finished_.store(true);
}

}  // namespace evrace::driver
