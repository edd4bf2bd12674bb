#pragma once
// Chunk compression with libzstd and liblz4 (LZ4 frame format, as MCAP's "lz4" requires).

#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "evrace/bag/mcap_types.hpp"

namespace evrace::bag {

// Replaces out with the compressed bytes. Throws BagError (naming what) when the library fails.
void compress(Compression compression, std::span<const uint8_t> in, std::vector<uint8_t>& out);

// Decompresses a chunk whose uncompressed size the record declares; the result must have exactly
// that size. Throws BagError naming `where` (file and offset) and the library's message.
void decompress(const std::string& compression, std::span<const uint8_t> in,
                uint64_t uncompressed_size, std::vector<uint8_t>& out, const std::string& where);

}  // namespace evrace::bag
