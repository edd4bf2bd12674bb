#pragma once
// diagnostic_msgs/DiagnosticArray on "/diagnostics" once per period, one DiagnosticStatus per
// registered stream: name "<node>: <stream>", level from HealthThresholds, and the KeyValues
// rate_hz, items_per_s, count_total, latency_p50_ms, latency_p90_ms, latency_p99_ms,
// latency_max_ms, drops_window, drops_<reason> (totals).

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "diagnostic_msgs/msg/DiagnosticArrayPubSubTypes.h"
#include "evrace/core/participant.hpp"
#include "evrace/core/publisher.hpp"
#include "evrace/core/stats.hpp"

namespace evrace::core {

enum class DiagnosticLevel : std::uint8_t { ok = 0, warn = 1, error = 2, stale = 3 };

// A check is off while its threshold is 0.
struct HealthThresholds {
  double min_rate_hz_warn = 0;      // rate below: WARN
  double min_rate_hz_error = 0;     // rate below: ERROR
  double latency_p99_ms_warn = 0;   // p99 above: WARN
  double latency_p99_ms_error = 0;  // p99 above: ERROR
  std::uint64_t drops_warn = 1;     // drops in the window at or above: WARN
  std::uint64_t drops_error = 0;    // drops in the window at or above: ERROR
};

struct Health {
  DiagnosticLevel level = DiagnosticLevel::ok;
  std::string message;  // "OK" or the failed checks, worst first
};

Health evaluate_health(const StatsSnapshot& s, const HealthThresholds& t);

// The DiagnosticStatus of one stream (the message builder behind DiagnosticsPublisher).
diagnostic_msgs::msg::DiagnosticStatus make_status(const std::string& name,
                                                   const std::string& hardware_id,
                                                   const StatsSnapshot& s,
                                                   const HealthThresholds& t);

class DiagnosticsPublisher {
 public:
  DiagnosticsPublisher(Participant& participant, std::string hardware_id,
                       std::chrono::milliseconds period = std::chrono::seconds(1),
                       std::string_view topic = "/diagnostics");
  ~DiagnosticsPublisher();  // stops the thread
  DiagnosticsPublisher(const DiagnosticsPublisher&) = delete;
  DiagnosticsPublisher& operator=(const DiagnosticsPublisher&) = delete;

  // `stats` must outlive this publisher. Register streams before start().
  void add(std::string stream_name, RateLatencyStats& stats, HealthThresholds thresholds = {});

  void start();
  void stop();  // idempotent

  // Takes a window from every stream and builds the array (also what the thread publishes).
  diagnostic_msgs::msg::DiagnosticArray collect();
  void publish_now();
  // Readers of the diagnostics topic matched so far.
  int matched() const { return publisher_.matched(); }
  bool wait_for_matched(int count, std::chrono::milliseconds timeout) const {
    return publisher_.wait_for_matched(count, timeout);
  }

 private:
  struct Stream {
    std::string name;
    RateLatencyStats* stats;
    HealthThresholds thresholds;
  };
  void run();

  Participant& participant_;
  std::string hardware_id_;
  std::chrono::milliseconds period_;
  Publisher<diagnostic_msgs::msg::DiagnosticArrayPubSubType> publisher_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  std::vector<Stream> streams_;
  std::thread thread_;
};

}  // namespace evrace::core
