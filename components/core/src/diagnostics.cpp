#include "evrace/core/diagnostics.hpp"

#include <fmt/core.h>

#include "evrace/core/clock.hpp"
#include "evrace/core/time_msg.hpp"

namespace evrace::core {

namespace {

void worsen(Health& h, DiagnosticLevel level, std::string what) {
  if (level > h.level) {
    h.level = level;
    h.message = what + (h.message.empty() ? "" : "; " + h.message);
  } else {
    h.message += (h.message.empty() ? "" : "; ") + what;
  }
}

diagnostic_msgs::msg::KeyValue key_value(const std::string& key, const std::string& value) {
  diagnostic_msgs::msg::KeyValue kv;
  kv.key(key);
  kv.value(value);
  return kv;
}

}  // namespace

Health evaluate_health(const StatsSnapshot& s, const HealthThresholds& t) {
  Health h;
  if (t.min_rate_hz_error > 0 && s.rate_hz < t.min_rate_hz_error) {
    worsen(h, DiagnosticLevel::error,
           fmt::format("rate {:.2f} Hz < {:g} Hz", s.rate_hz, t.min_rate_hz_error));
  } else if (t.min_rate_hz_warn > 0 && s.rate_hz < t.min_rate_hz_warn) {
    worsen(h, DiagnosticLevel::warn,
           fmt::format("rate {:.2f} Hz < {:g} Hz", s.rate_hz, t.min_rate_hz_warn));
  }
  if (t.latency_p99_ms_error > 0 && s.latency_p99_ms > t.latency_p99_ms_error) {
    worsen(
        h, DiagnosticLevel::error,
        fmt::format("latency p99 {:.3f} ms > {:g} ms", s.latency_p99_ms, t.latency_p99_ms_error));
  } else if (t.latency_p99_ms_warn > 0 && s.latency_p99_ms > t.latency_p99_ms_warn) {
    worsen(h, DiagnosticLevel::warn,
           fmt::format("latency p99 {:.3f} ms > {:g} ms", s.latency_p99_ms, t.latency_p99_ms_warn));
  }
  if (t.drops_error > 0 && s.window_drops >= t.drops_error) {
    worsen(h, DiagnosticLevel::error, fmt::format("{} drops", s.window_drops));
  } else if (t.drops_warn > 0 && s.window_drops >= t.drops_warn) {
    worsen(h, DiagnosticLevel::warn, fmt::format("{} drops", s.window_drops));
  }
  if (h.message.empty()) h.message = "OK";
  return h;
}

diagnostic_msgs::msg::DiagnosticStatus make_status(const std::string& name,
                                                   const std::string& hardware_id,
                                                   const StatsSnapshot& s,
                                                   const HealthThresholds& t) {
  const Health h = evaluate_health(s, t);
  diagnostic_msgs::msg::DiagnosticStatus status;
  status.level(static_cast<std::uint8_t>(h.level));
  status.name(name);
  status.message(h.message);
  status.hardware_id(hardware_id);
  auto& v = status.values();
  v.push_back(key_value("rate_hz", fmt::format("{:.2f}", s.rate_hz)));
  v.push_back(key_value("items_per_s", fmt::format("{:.1f}", s.items_per_s)));
  v.push_back(key_value("count_total", fmt::format("{}", s.total_count)));
  v.push_back(key_value("latency_p50_ms", fmt::format("{:.3f}", s.latency_p50_ms)));
  v.push_back(key_value("latency_p90_ms", fmt::format("{:.3f}", s.latency_p90_ms)));
  v.push_back(key_value("latency_p99_ms", fmt::format("{:.3f}", s.latency_p99_ms)));
  v.push_back(key_value("latency_max_ms", fmt::format("{:.3f}", s.latency_max_ms)));
  v.push_back(key_value("drops_window", fmt::format("{}", s.window_drops)));
  for (const auto& [reason, n] : s.drops) {
    v.push_back(key_value("drops_" + reason, fmt::format("{}", n)));
  }
  return status;
}

DiagnosticsPublisher::DiagnosticsPublisher(Participant& participant, std::string hardware_id,
                                           std::chrono::milliseconds period, std::string_view topic)
    : participant_(participant),
      hardware_id_(std::move(hardware_id)),
      period_(period),
      publisher_(participant, topic, profiles::default_writer) {}

DiagnosticsPublisher::~DiagnosticsPublisher() { stop(); }

void DiagnosticsPublisher::add(std::string stream_name, RateLatencyStats& stats,
                               HealthThresholds thresholds) {
  std::lock_guard lock(mutex_);
  streams_.push_back(Stream{std::move(stream_name), &stats, thresholds});
}

diagnostic_msgs::msg::DiagnosticArray DiagnosticsPublisher::collect() {
  diagnostic_msgs::msg::DiagnosticArray array;
  array.header().stamp(to_time_msg(now_ns()));
  const std::int64_t now = monotonic_ns();
  std::lock_guard lock(mutex_);
  for (const auto& s : streams_) {
    array.status().push_back(
        make_status(fmt::format("{}: {}", participant_.names().node_name(), s.name), hardware_id_,
                    s.stats->take(now), s.thresholds));
  }
  return array;
}

void DiagnosticsPublisher::publish_now() { publisher_.publish(collect()); }

void DiagnosticsPublisher::start() {
  std::lock_guard lock(mutex_);
  if (thread_.joinable()) return;
  stopping_ = false;
  thread_ = std::thread([this] { run(); });
}

void DiagnosticsPublisher::stop() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void DiagnosticsPublisher::run() {
  auto next = std::chrono::steady_clock::now() + period_;
  for (;;) {
    {
      std::unique_lock lock(mutex_);
      if (wake_.wait_until(lock, next, [this] { return stopping_; })) return;
    }
    publish_now();
    next += period_;  // fixed rate, no drift...
    const auto now = std::chrono::steady_clock::now();
    if (next < now) next = now + period_;  // ...but no burst after a stall
  }
}

}  // namespace evrace::core
