// "libcaer" codec (iniVation libcaer_driver): per event a little-endian uint32 data word
// (valid bit 0, polarity bit 1, y bits 2-16, x bits 17-31) and an int32 timestamp in us.

#include "codec_impl.hpp"

namespace evrace::events::detail {
namespace {

constexpr size_t kLibcaerBytes = 8;
constexpr int64_t kRolloverNs = (int64_t{1} << 31) * 1000;  // int32 us timestamp wraps at 2^31

class LibcaerDecoder final : public FixedRecordDecoder {
 public:
  explicit LibcaerDecoder(Resolution resolution) : FixedRecordDecoder(resolution, kLibcaerBytes) {}

  DecodeStats decode(std::span<const uint8_t> payload, uint64_t time_base_ns,
                     std::vector<Event>& out) override {
    DecodeStats stats;
    const size_t count = begin_records(payload, stats, out);
    const bool check_range = resolution_.known();
    // As the libcaer driver's decoder: time_base holds the high part; a timestamp smaller than
    // the previous one inside the packet is a rollover of the 31-bit us counter.
    int64_t high_ns = static_cast<int64_t>(time_base_ns);
    int64_t last_ts = 0;
    const uint8_t* p = payload.data();
    for (size_t i = 0; i < count; ++i, p += kLibcaerBytes) {
      const uint32_t data = load_le32(p);
      const auto ts = static_cast<int32_t>(load_le32(p + 4));
      if (ts < 0) {  // libcaer timestamps are non-negative; a negative one is corruption
        ++stats.bad_words;
        continue;
      }
      if (ts < last_ts) high_ns += kRolloverNs;  // invalid events still carry sensor time
      last_ts = ts;
      if ((data & 1U) == 0) {
        ++stats.invalid;
        continue;
      }
      Event e;
      e.p = static_cast<uint8_t>((data >> 1) & 1U);
      const uint32_t y = (data >> 2) & 0x7FFF;
      const uint32_t x = (data >> 17) & 0x7FFF;
      e.x = static_cast<uint16_t>(x);
      e.y = static_cast<uint16_t>(y);
      if (check_range && (x >= resolution_.width || y >= resolution_.height)) {
        ++stats.out_of_range;
        continue;
      }
      e.t_ns = high_ns + int64_t{ts} * 1000;
      out.push_back(e);
      ++stats.events;
    }
    return stats;
  }
};

}  // namespace

std::unique_ptr<PacketDecoder> make_libcaer_decoder(Resolution resolution) {
  return std::make_unique<LibcaerDecoder>(resolution);
}

}  // namespace evrace::events::detail
