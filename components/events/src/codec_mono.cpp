// "mono" codec: one little-endian uint64 per event, p<<63 | y<<48 | x<<32 | dt (ns after time_base).

#include <fmt/format.h>

#include <limits>

#include "codec_impl.hpp"

namespace evrace::events::detail {
namespace {

constexpr size_t kMonoBytes = 8;
constexpr uint32_t kMonoMaxY = 0x7FFF;  // 15 bits

class MonoDecoder final : public FixedRecordDecoder {
 public:
  explicit MonoDecoder(Resolution resolution) : FixedRecordDecoder(resolution, kMonoBytes) {}

  DecodeStats decode(std::span<const uint8_t> payload, uint64_t time_base_ns,
                     std::vector<Event>& out) override {
    DecodeStats stats;
    const size_t count = begin_records(payload, stats, out);
    const bool check_range = resolution_.known();
    const auto base = static_cast<int64_t>(time_base_ns);
    // Mono packets are independent of each other, so "backwards" is judged inside one packet.
    uint32_t last_dt = 0;
    const uint8_t* p = payload.data();
    for (size_t i = 0; i < count; ++i, p += kMonoBytes) {
      const uint64_t word = load_le64(p);
      Event e;
      e.p = static_cast<uint8_t>(word >> 63);
      e.y = static_cast<uint16_t>((word >> 48) & kMonoMaxY);
      e.x = static_cast<uint16_t>((word >> 32) & 0xFFFF);
      const auto dt = static_cast<uint32_t>(word);
      if (check_range && (e.x >= resolution_.width || e.y >= resolution_.height)) {
        ++stats.out_of_range;
        continue;
      }
      if (dt < last_dt) {
        ++stats.time_backwards;
        continue;
      }
      last_dt = dt;
      e.t_ns = base + dt;
      out.push_back(e);
      ++stats.events;
    }
    return stats;
  }
};

class MonoEncoder final : public PacketEncoder {
 public:
  uint64_t encode(std::span<const Event> events, std::vector<uint8_t>& payload) override {
    payload.resize(events.size() * kMonoBytes);
    if (events.empty()) return 0;
    const int64_t base = events.front().t_ns;
    if (base < 0) {
      throw FormatError(fmt::format("mono encoder: event 0 has negative time {} ns", base));
    }
    int64_t last_t = base;
    uint8_t* out = payload.data();
    for (size_t i = 0; i < events.size(); ++i, out += kMonoBytes) {
      const Event& e = events[i];
      if (e.t_ns < last_t) {
        throw FormatError(fmt::format(
            "mono encoder: time goes backwards at event {}: {} ns after {} ns", i, e.t_ns, last_t));
      }
      const int64_t dt = e.t_ns - base;
      if (dt > std::numeric_limits<uint32_t>::max()) {
        throw FormatError(fmt::format(
            "mono encoder: event {} is {} ns after the packet's first event; dt must fit 32 bits "
            "(packets must span less than 4.29 s)", i, dt));
      }
      if (e.y > kMonoMaxY) {
        throw FormatError(fmt::format("mono encoder: event {} has y = {}, more than 15 bits", i, e.y));
      }
      if (e.p > 1) {
        throw FormatError(fmt::format("mono encoder: event {} has polarity {}, not 0/1", i, e.p));
      }
      const uint64_t word = (static_cast<uint64_t>(e.p) << 63) | (static_cast<uint64_t>(e.y) << 48) |
                            (static_cast<uint64_t>(e.x) << 32) | static_cast<uint64_t>(dt);
      store_le64(out, word);
      last_t = e.t_ns;
    }
    return static_cast<uint64_t>(base);
  }
};

}  // namespace

std::unique_ptr<PacketDecoder> make_mono_decoder(Resolution resolution) {
  return std::make_unique<MonoDecoder>(resolution);
}

std::unique_ptr<PacketEncoder> make_mono_encoder() { return std::make_unique<MonoEncoder>(); }

}  // namespace evrace::events::detail
