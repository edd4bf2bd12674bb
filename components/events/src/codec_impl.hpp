#pragma once
// Private to the codec sources: one factory per encoding, used by make_decoder/make_encoder.

#include <cstdint>
#include <memory>
#include <span>
#include <vector>

#include "evrace/events/codec.hpp"

namespace evrace::events::detail {

std::unique_ptr<PacketDecoder> make_mono_decoder(Resolution resolution);
std::unique_ptr<PacketDecoder> make_evt3_decoder(Resolution resolution);
std::unique_ptr<PacketDecoder> make_libcaer_decoder(Resolution resolution);
std::unique_ptr<PacketEncoder> make_mono_encoder();
std::unique_ptr<PacketEncoder> make_evt3_encoder();

// Base of the decoders of fixed-size records whose packets stand alone (mono, libcaer): no state
// to reset between packets.
class FixedRecordDecoder : public PacketDecoder {
 public:
  void reset() override {}

 protected:
  FixedRecordDecoder(Resolution resolution, size_t record_bytes)
      : resolution_(resolution), record_bytes_(record_bytes) {}
  // Number of whole records in payload, with room reserved for them in out; a truncated last
  // record counts as one bad word.
  size_t begin_records(std::span<const uint8_t> payload, DecodeStats& stats,
                       std::vector<Event>& out) const {
    if (payload.size() % record_bytes_ != 0) stats.bad_words += 1;
    const size_t count = payload.size() / record_bytes_;
    out.reserve(out.size() + count);
    return count;
  }

  Resolution resolution_;

 private:
  size_t record_bytes_;
};

// Little-endian loads/stores that do not depend on alignment (payload bytes come from DDS).
inline uint16_t load_le16(const uint8_t* p) {
  return static_cast<uint16_t>(p[0] | (p[1] << 8));
}
inline uint32_t load_le32(const uint8_t* p) {
  return static_cast<uint32_t>(p[0]) | (static_cast<uint32_t>(p[1]) << 8) |
         (static_cast<uint32_t>(p[2]) << 16) | (static_cast<uint32_t>(p[3]) << 24);
}
inline uint64_t load_le64(const uint8_t* p) {
  return static_cast<uint64_t>(load_le32(p)) | (static_cast<uint64_t>(load_le32(p + 4)) << 32);
}
inline void store_le16(uint8_t* p, uint16_t v) {
  p[0] = static_cast<uint8_t>(v);
  p[1] = static_cast<uint8_t>(v >> 8);
}
inline void store_le64(uint8_t* p, uint64_t v) {
  for (int i = 0; i < 8; ++i) p[i] = static_cast<uint8_t>(v >> (8 * i));
}

}  // namespace evrace::events::detail
