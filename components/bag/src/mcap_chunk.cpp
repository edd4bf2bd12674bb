#include "mcap_chunk.hpp"

#include <fmt/format.h>

#include "compression.hpp"
#include "crc32.hpp"
#include "evrace/bag/bag_error.hpp"
#include "input_file.hpp"

namespace evrace::bag {

void open_chunk(const ChunkRecord& chunk, const std::string& file, uint64_t chunk_offset,
                std::vector<uint8_t>& buffer, const ChunkRecordVisitor& visit)
{
  const std::string where = fmt::format("{}: offset {}: Chunk", file, chunk_offset);
  decompress(chunk.compression, chunk.records, chunk.uncompressed_size, buffer, where);
  if (chunk.uncompressed_crc != 0) {  // 0 means "not computed" in MCAP
    const uint32_t actual = crc32(buffer);
    if (actual != chunk.uncompressed_crc) {
      throw BagError(fmt::format("{}: uncompressed CRC mismatch: stored 0x{:08x}, computed 0x{:08x}",
                                 where, chunk.uncompressed_crc, actual));
    }
  }
  uint64_t pos = 0;
  const std::string inner_file = fmt::format("{} (chunk at offset {}, uncompressed)", file, chunk_offset);
  while (pos < buffer.size()) {
    if (buffer.size() - pos < kRecordPrefix) {
      throw BagError(fmt::format("{}: record at chunk offset {} is cut off ({} bytes left)", where,
                                 pos, buffer.size() - pos));
    }
    const uint8_t opcode = buffer[pos];
    const uint64_t len = load_u64(buffer.data() + pos + 1);
    if (len > buffer.size() - pos - kRecordPrefix) {
      throw BagError(fmt::format("{}: {} record at chunk offset {} declares {} bytes, {} left", where,
                                 opcode_name(opcode), pos, len, buffer.size() - pos - kRecordPrefix));
    }
    ByteReader body(std::span<const uint8_t>(buffer).subspan(pos + kRecordPrefix, len), inner_file,
                    pos + kRecordPrefix, opcode_name(opcode));
    visit(opcode, body, pos);
    pos += kRecordPrefix + len;
  }
}

}  // namespace evrace::bag
