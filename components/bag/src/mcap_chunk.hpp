#pragma once
// Opening a Chunk record: decompress, check the uncompressed CRC, walk the inner records.
// Shared by the streaming and the indexed reader. Internal to evrace_bag.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "mcap_records.hpp"

namespace evrace::bag {

// offset_in_chunk: where the inner record starts in the uncompressed records.
using ChunkRecordVisitor =
    std::function<void(uint8_t opcode, ByteReader& body, uint64_t offset_in_chunk)>;

// chunk_offset: file offset of the Chunk record (for messages). buffer: scratch for the
// uncompressed bytes. Throws BagError on a CRC mismatch (both values), a corrupt compressed
// stream or an inner record that overruns the chunk.
void open_chunk(const ChunkRecord& chunk, const std::string& file, uint64_t chunk_offset,
                std::vector<uint8_t>& buffer, const ChunkRecordVisitor& visit);

}  // namespace evrace::bag
