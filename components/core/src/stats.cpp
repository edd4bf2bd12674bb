#include "evrace/core/stats.hpp"

#include <algorithm>
#include <cmath>

#include "evrace/core/clock.hpp"

namespace evrace::core {

double percentile_nearest_rank(const std::vector<double>& sorted, double p) {
  if (sorted.empty()) return 0;
  const double n = static_cast<double>(sorted.size());
  auto rank = static_cast<std::size_t>(std::ceil(std::clamp(p, 0.0, 100.0) / 100.0 * n));
  if (rank == 0) rank = 1;
  return sorted[rank - 1];
}

RateLatencyStats::RateLatencyStats(std::size_t latency_capacity)
    : RateLatencyStats(latency_capacity, monotonic_ns()) {}

RateLatencyStats::RateLatencyStats(std::size_t latency_capacity, std::int64_t start_ns)
    : latencies_ms_(std::max<std::size_t>(latency_capacity, 1)),
      capacity_(std::max<std::size_t>(latency_capacity, 1)),
      window_start_ns_(start_ns) {}

void RateLatencyStats::record(std::int64_t latency_ns, std::uint64_t items) {
  const double ms = static_cast<double>(latency_ns) / 1e6;
  std::lock_guard lock(mutex_);
  latencies_ms_[next_] = ms;
  next_ = (next_ + 1) % capacity_;
  filled_ = std::min(filled_ + 1, capacity_);
  max_ms_ = has_latency_ ? std::max(max_ms_, ms) : ms;
  has_latency_ = true;
  ++window_count_;
  window_items_ += items;
  ++total_count_;
  total_items_ += items;
}

void RateLatencyStats::record_count(std::uint64_t items) {
  std::lock_guard lock(mutex_);
  ++window_count_;
  window_items_ += items;
  ++total_count_;
  total_items_ += items;
}

void RateLatencyStats::add_drop(std::string_view reason, std::uint64_t n) {
  std::lock_guard lock(mutex_);
  auto it = drops_.find(reason);
  if (it == drops_.end()) it = drops_.emplace(std::string(reason), 0).first;
  it->second += n;
  window_drops_ += n;
}

StatsSnapshot RateLatencyStats::take() { return take(monotonic_ns()); }

StatsSnapshot RateLatencyStats::take(std::int64_t now_ns) {
  std::vector<double> sorted;
  StatsSnapshot s;
  {
    std::lock_guard lock(mutex_);
    sorted.assign(latencies_ms_.begin(), latencies_ms_.begin() + static_cast<long>(filled_));
    s.total_count = total_count_;
    s.total_items = total_items_;
    s.window_count = window_count_;
    s.window_s = static_cast<double>(now_ns - window_start_ns_) / 1e9;
    if (s.window_s > 0) {
      s.rate_hz = static_cast<double>(window_count_) / s.window_s;
      s.items_per_s = static_cast<double>(window_items_) / s.window_s;
    }
    s.latency_max_ms = has_latency_ ? max_ms_ : 0;
    s.window_drops = window_drops_;
    s.drops.insert(drops_.begin(), drops_.end());
    // Next window.
    window_start_ns_ = now_ns;
    window_count_ = window_items_ = window_drops_ = 0;
    next_ = filled_ = 0;
    max_ms_ = 0;
    has_latency_ = false;
  }
  std::sort(sorted.begin(), sorted.end());
  s.latency_samples = sorted.size();
  s.latency_p50_ms = percentile_nearest_rank(sorted, 50);
  s.latency_p90_ms = percentile_nearest_rank(sorted, 90);
  s.latency_p99_ms = percentile_nearest_rank(sorted, 99);
  return s;
}

}  // namespace evrace::core
