#pragma once
// CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320, init and final xor 0xFFFFFFFF), the CRC
// MCAP uses for chunks, the data section and the summary.

#include <cstddef>
#include <cstdint>
#include <span>

namespace evrace::bag {

class Crc32 {
 public:
  Crc32() = default;
  explicit Crc32(uint32_t crc_so_far) : state_(crc_so_far ^ 0xFFFFFFFFu) {}  // resume (zlib style)
  void update(std::span<const uint8_t> bytes);
  uint32_t value() const { return state_ ^ 0xFFFFFFFFu; }

 private:
  uint32_t state_ = 0xFFFFFFFFu;
};

uint32_t crc32(std::span<const uint8_t> bytes);

}  // namespace evrace::bag
