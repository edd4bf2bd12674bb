#include "evrace/driver/packet_monitor.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/core.h>

#include "evrace/core/clock.hpp"
#include "evrace/core/time_msg.hpp"

namespace evrace::driver {

namespace {
constexpr size_t kWindowLatencies = 8192;
constexpr size_t kWholeRunLatencies = 1U << 18;  // about 4 min of 1 ms packets
}

PacketMonitor::PacketMonitor(bool keep_events)
    : keep_events_(keep_events),
      window_(kWindowLatencies),
      whole_(kWholeRunLatencies),
      transport_window_(kWindowLatencies),
      transport_whole_(kWholeRunLatencies) {}

void PacketMonitor::on_packet(const event_camera_msgs::msg::EventPacket& msg, int64_t receive_ns,
                              const core::SampleMeta& meta) {
  on_packet(msg, receive_ns);
  const int64_t transport_ns = meta.reception_timestamp_ns - meta.source_timestamp_ns;
  transport_window_.record(transport_ns);
  transport_whole_.record(transport_ns);
}

void PacketMonitor::on_packet(const event_camera_msgs::msg::EventPacket& msg, int64_t receive_ns) {
  std::lock_guard lock(mutex_);
  const uint64_t seq = msg.seq();
  if (have_seq_) {
    if (seq > totals_.last_seq) {
      totals_.seq_gaps += seq - totals_.last_seq - 1;
    } else {
      ++totals_.seq_restarts;
    }
  } else {
    have_seq_ = true;
    totals_.first_seq = seq;
  }
  totals_.last_seq = seq;
  ++totals_.packets;
  totals_.bytes += msg.events().size();
  totals_.resolution = {msg.width(), msg.height()};
  totals_.encoding = msg.encoding();

  uint64_t decoded = 0;
  auto it = decoders_.find(msg.encoding());
  if (it == decoders_.end()) {
    const auto encoding = events::parse_encoding(msg.encoding());
    if (encoding) {
      it = decoders_.emplace(msg.encoding(), events::make_decoder(*encoding, totals_.resolution))
               .first;
    }
  }
  if (it == decoders_.end()) {
    ++totals_.unknown_encoding;
    window_.add_drop("unknown_encoding");
    whole_.add_drop("unknown_encoding");
  } else {
    scratch_.clear();
    const events::DecodeStats s = it->second->decode(msg.events(), msg.time_base(), scratch_);
    decoded = s.events;
    const uint64_t drops = s.out_of_range + s.bad_words + s.time_backwards;
    if (drops > 0) {
      totals_.decode_drops += drops;
      window_.add_drop("decode", drops);
      whole_.add_drop("decode", drops);
    }
    if (keep_events_) {
      kept_.insert(kept_.end(), scratch_.begin(), scratch_.end());
    }
    if (recent_max_ > 0) {
      // Only the newest recent_max_ events can stay: copy no more than those.
      const size_t n = std::min(scratch_.size(), recent_max_);
      recent_.insert(recent_.end(), scratch_.end() - static_cast<std::ptrdiff_t>(n), scratch_.end());
      if (recent_.size() > recent_max_) {
        recent_.erase(recent_.begin(),
                      recent_.begin() + static_cast<std::ptrdiff_t>(recent_.size() - recent_max_));
      }
    }
  }
  totals_.events += decoded;
  const int64_t latency = receive_ns - core::from_time_msg(msg.header().stamp());
  window_.record(latency, decoded);
  whole_.record(latency, decoded);
}

core::StatsSnapshot PacketMonitor::take_window(int64_t monotonic_now_ns) {
  return window_.take(monotonic_now_ns);
}

core::StatsSnapshot PacketMonitor::take_whole(int64_t monotonic_now_ns) {
  return whole_.take(monotonic_now_ns);
}

core::StatsSnapshot PacketMonitor::take_transport_window(int64_t monotonic_now_ns) {
  return transport_window_.take(monotonic_now_ns);
}

core::StatsSnapshot PacketMonitor::take_transport_whole(int64_t monotonic_now_ns) {
  return transport_whole_.take(monotonic_now_ns);
}

void PacketMonitor::keep_recent(size_t max_events) {
  std::lock_guard lock(mutex_);
  recent_max_ = max_events;
}

std::vector<events::Event> PacketMonitor::recent_events() const {
  std::lock_guard lock(mutex_);
  return {recent_.begin(), recent_.end()};
}

std::string format_status(const core::StatsSnapshot& w, uint64_t lost_in_window,
                          uint64_t decode_drops_in_window) {
  return fmt::format(
      "{:6.0f} packets/s {:7.3f} Mev/s | lost {} | latency p50 {:.2f} p99 {:.2f} max {:.2f} ms | "
      "decode drops {}",
      w.rate_hz, w.items_per_s / 1e6, lost_in_window, w.latency_p50_ms, w.latency_p99_ms,
      w.latency_max_ms, decode_drops_in_window);
}

std::string format_status(const core::StatsSnapshot& w, const core::StatsSnapshot& transport,
                          uint64_t lost_in_window, uint64_t decode_drops_in_window) {
  return fmt::format(
      "{:6.0f} packets/s {:7.3f} Mev/s | lost {} | latency p50 {:.2f} p99 {:.2f} max {:.2f} ms | "
      "transport p50 {:.3f} p99 {:.3f} ms | decode drops {}",
      w.rate_hz, w.items_per_s / 1e6, lost_in_window, w.latency_p50_ms, w.latency_p99_ms,
      w.latency_max_ms, transport.latency_p50_ms, transport.latency_p99_ms,
      decode_drops_in_window);
}

std::string render_ascii(const std::vector<events::Event>& events, events::Resolution resolution,
                         int columns, int rows) {
  if (!resolution.known() || columns <= 0 || rows <= 0) {
    return "";
  }
  std::vector<int> counts(static_cast<size_t>(columns * rows), 0);
  int peak = 0;
  for (const events::Event& e : events) {
    if (!resolution.contains(e)) continue;
    const auto c = static_cast<size_t>(e.x * static_cast<uint32_t>(columns) / resolution.width);
    const auto r = static_cast<size_t>(e.y * static_cast<uint32_t>(rows) / resolution.height);
    int& n = counts[r * static_cast<size_t>(columns) + c];
    ++n;
    peak = std::max(peak, n);
  }
  static constexpr char kShades[] = " .:-=+*#%@";
  std::string out;
  for (int r = 0; r < rows; ++r) {
    out += "    |";
    for (int c = 0; c < columns; ++c) {
      const int n = counts[static_cast<size_t>(r * columns + c)];
      // Square root so that faint noise stays visible next to the dense edges.
      const double level = peak > 0 ? std::sqrt(static_cast<double>(n) / peak) : 0.0;
      out += kShades[static_cast<size_t>(std::lround(level * 9.0))];
    }
    out += "|\n";
  }
  return out;
}

MonitorTotals PacketMonitor::totals() const {
  std::lock_guard lock(mutex_);
  return totals_;
}

std::vector<events::Event> PacketMonitor::events() const {
  std::lock_guard lock(mutex_);
  return kept_;
}

}  // namespace evrace::driver
