#pragma once
// Message rate, latency percentiles and drop counters of one stream, for diagnostics.
// record()/add_drop() come from a listener or worker thread, take() from the diagnostics thread;
// a mutex keeps them apart (both are cheap: no allocation on record()).
//
// Windows: take() closes the current window (rate, latency percentiles, window drops) and starts
// the next; totals run since construction. Latencies kept per window are bounded: the most recent
// `latency_capacity` samples (older ones are overwritten; the max stays exact).

#include <cstddef>
#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

namespace evrace::core {

// Nearest-rank percentile (p in [0, 100]) of ascending `sorted`: the smallest value with at least
// p % of the samples at or below it. Empty input: 0.
double percentile_nearest_rank(const std::vector<double>& sorted, double p);

struct StatsSnapshot {
  std::uint64_t total_count = 0;   // messages since construction
  std::uint64_t total_items = 0;   // e.g. events since construction
  std::uint64_t window_count = 0;  // messages in this window
  double window_s = 0;
  double rate_hz = 0;  // window_count / window_s
  double items_per_s = 0;
  std::uint64_t latency_samples = 0;  // latencies behind the percentiles (<= capacity)
  double latency_p50_ms = 0;
  double latency_p90_ms = 0;
  double latency_p99_ms = 0;
  double latency_max_ms = 0;
  std::uint64_t window_drops = 0;              // all reasons, this window
  std::map<std::string, std::uint64_t> drops;  // totals by reason
};

class RateLatencyStats {
 public:
  explicit RateLatencyStats(std::size_t latency_capacity = 8192);
  // Same, with the window's start given (monotonic ns) for deterministic tests.
  RateLatencyStats(std::size_t latency_capacity, std::int64_t start_ns);

  // One message with its latency (receive time minus the data's stamp) and item count.
  void record(std::int64_t latency_ns, std::uint64_t items = 1);
  // One message whose latency is unknown.
  void record_count(std::uint64_t items = 1);
  void add_drop(std::string_view reason, std::uint64_t n = 1);

  // Closes the window at `now_ns` (monotonic) and returns its numbers.
  StatsSnapshot take(std::int64_t now_ns);
  StatsSnapshot take();

 private:
  mutable std::mutex mutex_;
  std::vector<double> latencies_ms_;  // ring buffer of the window's latencies
  std::size_t capacity_;
  std::size_t next_ = 0;
  std::size_t filled_ = 0;
  double max_ms_ = 0;
  bool has_latency_ = false;
  std::int64_t window_start_ns_;
  std::uint64_t window_count_ = 0;
  std::uint64_t window_items_ = 0;
  std::uint64_t window_drops_ = 0;
  std::uint64_t total_count_ = 0;
  std::uint64_t total_items_ = 0;
  std::map<std::string, std::uint64_t, std::less<>> drops_;
};

}  // namespace evrace::core
