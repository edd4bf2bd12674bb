#include "evrace/driver/packetizer.hpp"

#include <stdexcept>

#include <fmt/core.h>

namespace evrace::driver {

namespace {

int64_t floor_to(int64_t t, int64_t period) {
  int64_t q = t / period;
  if (t % period != 0 && t < 0) {
    --q;
  }
  return q * period;
}

}  // namespace

void validate(const PacketizerConfig& config) {
  const bool by_time = config.period_ns > 0;
  const bool by_count = config.events_per_packet > 0;
  if (by_time == by_count) {
    throw std::invalid_argument(fmt::format(
        "packetizer: exactly one of period ({} ns) and events_per_packet ({}) must be > 0",
        config.period_ns, config.events_per_packet));
  }
  if (config.period_ns < 0) {
    throw std::invalid_argument(
        fmt::format("packetizer: period {} ns is negative", config.period_ns));
  }
  if (config.encoding != events::Encoding::Evt3 && config.encoding != events::Encoding::Mono) {
    throw std::invalid_argument(fmt::format("packetizer: encoding '{}' cannot be encoded (evt3, mono)",
                                            events::encoding_name(config.encoding)));
  }
}

Packetizer::Packetizer(const PacketizerConfig& config) : config_(config) {
  validate(config_);
  encoder_ = events::make_encoder(config_.encoding);
}

void Packetizer::push(std::span<const events::Event> events, std::vector<Packet>& out) {
  const bool by_time = config_.period_ns > 0;
  for (const events::Event& e : events) {
    if (have_last_ && e.t_ns < last_t_ns_) {
      ++stats_.time_backwards;  // a guard, not an error: the stream keeps flowing
      continue;
    }
    have_last_ = true;
    last_t_ns_ = e.t_ns;
    if (by_time) {
      if (have_window_ && e.t_ns >= window_end_ns_) {
        close_packet(window_end_ns_, out);
        have_window_ = false;
      }
      if (!have_window_) {
        window_end_ns_ = floor_to(e.t_ns, config_.period_ns) + config_.period_ns;
        have_window_ = true;
      }
      pending_.push_back(e);
    } else {
      pending_.push_back(e);
      if (pending_.size() >= config_.events_per_packet) {
        close_packet(e.t_ns, out);
      }
    }
  }
}

void Packetizer::flush(std::vector<Packet>& out) {
  if (!pending_.empty()) {
    close_packet(pending_.back().t_ns, out);
  }
  have_window_ = false;
}

void Packetizer::close_packet(int64_t due_t_ns, std::vector<Packet>& out) {
  if (pending_.empty()) {
    return;
  }
  Packet packet;
  try {
    packet.time_base_ns = encoder_->encode(pending_, packet.payload);
  } catch (const events::FormatError&) {
    // E.g. a mono packet longer than its 32-bit ns offsets allow: count it and go on.
    ++stats_.encode_errors;
    stats_.encode_dropped_events += pending_.size();
    pending_.clear();
    return;
  }
  packet.seq = next_seq_++;
  packet.first_t_ns = pending_.front().t_ns;
  packet.last_t_ns = pending_.back().t_ns;
  packet.due_t_ns = due_t_ns;
  packet.event_count = pending_.size();
  ++stats_.packets;
  stats_.events += pending_.size();
  pending_.clear();
  out.push_back(std::move(packet));
}

}  // namespace evrace::driver
