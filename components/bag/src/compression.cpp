#include "compression.hpp"

#include <fmt/format.h>
#include <lz4frame.h>
#include <zstd.h>

#include "evrace/bag/bag_error.hpp"

namespace evrace::bag {

const char* compression_name(Compression compression)
{
  switch (compression) {
    case Compression::None: return "";
    case Compression::Zstd: return "zstd";
    case Compression::Lz4: return "lz4";
  }
  return "";
}

void compress(Compression compression, std::span<const uint8_t> in, std::vector<uint8_t>& out)
{
  switch (compression) {
    case Compression::None:
      out.assign(in.begin(), in.end());
      return;
    case Compression::Zstd: {
      out.resize(ZSTD_compressBound(in.size()));
      // Level 1: the recorder must keep up with a 24 Mev/s stream on one core.
      const size_t n = ZSTD_compress(out.data(), out.size(), in.data(), in.size(), 1);
      if (ZSTD_isError(n)) {
        throw BagError(fmt::format("zstd compression of a {} byte chunk failed: {}", in.size(),
                                   ZSTD_getErrorName(n)));
      }
      out.resize(n);
      return;
    }
    case Compression::Lz4: {
      LZ4F_preferences_t prefs{};
      prefs.frameInfo.contentSize = in.size();
      out.resize(LZ4F_compressFrameBound(in.size(), &prefs));
      const size_t n = LZ4F_compressFrame(out.data(), out.size(), in.data(), in.size(), &prefs);
      if (LZ4F_isError(n)) {
        throw BagError(fmt::format("lz4 compression of a {} byte chunk failed: {}", in.size(),
                                   LZ4F_getErrorName(n)));
      }
      out.resize(n);
      return;
    }
  }
}

namespace {

void decompress_lz4(std::span<const uint8_t> in, std::vector<uint8_t>& out, const std::string& where)
{
  LZ4F_dctx* ctx = nullptr;
  if (LZ4F_isError(LZ4F_createDecompressionContext(&ctx, LZ4F_VERSION))) {
    throw BagError(fmt::format("{}: cannot create an lz4 decompression context", where));
  }
  size_t out_pos = 0;
  size_t in_pos = 0;
  size_t hint = 1;
  while (in_pos < in.size() && hint != 0) {
    size_t dst_size = out.size() - out_pos;
    size_t src_size = in.size() - in_pos;
    hint = LZ4F_decompress(ctx, out.data() + out_pos, &dst_size, in.data() + in_pos, &src_size,
                           nullptr);
    if (LZ4F_isError(hint)) {
      LZ4F_freeDecompressionContext(ctx);
      throw BagError(fmt::format("{}: corrupt lz4 chunk: {}", where, LZ4F_getErrorName(hint)));
    }
    out_pos += dst_size;
    in_pos += src_size;
    if (dst_size == 0 && src_size == 0) {
      break;  // no progress: output full but the frame wants more room
    }
  }
  LZ4F_freeDecompressionContext(ctx);
  if (hint != 0 || out_pos != out.size()) {
    throw BagError(fmt::format("{}: corrupt lz4 chunk: frame {} ({} of {} bytes decoded)", where,
                               hint != 0 ? "incomplete" : "complete", out_pos, out.size()));
  }
}

}  // namespace

void decompress(const std::string& compression, std::span<const uint8_t> in,
                uint64_t uncompressed_size, std::vector<uint8_t>& out, const std::string& where)
{
  // A corrupt size field must not make us allocate terabytes.
  constexpr uint64_t kMaxChunk = uint64_t{1} << 34;
  if (uncompressed_size > kMaxChunk) {
    throw BagError(fmt::format("{}: chunk uncompressed_size {} is implausible (limit {})", where,
                               uncompressed_size, kMaxChunk));
  }
  if (compression.empty()) {
    if (in.size() != uncompressed_size) {
      throw BagError(fmt::format("{}: uncompressed chunk holds {} bytes, uncompressed_size says {}",
                                 where, in.size(), uncompressed_size));
    }
    out.assign(in.begin(), in.end());
    return;
  }
  out.resize(uncompressed_size);
  if (compression == "zstd") {
    const size_t n = ZSTD_decompress(out.data(), out.size(), in.data(), in.size());
    if (ZSTD_isError(n)) {
      throw BagError(fmt::format("{}: corrupt zstd chunk: {}", where, ZSTD_getErrorName(n)));
    }
    if (n != uncompressed_size) {
      throw BagError(fmt::format("{}: zstd chunk decompressed to {} bytes, uncompressed_size says {}",
                                 where, n, uncompressed_size));
    }
    return;
  }
  if (compression == "lz4") {
    decompress_lz4(in, out, where);
    return;
  }
  throw BagError(fmt::format("{}: unsupported chunk compression \"{}\" (supported: \"\", zstd, lz4)",
                             where, compression));
}

}  // namespace evrace::bag
