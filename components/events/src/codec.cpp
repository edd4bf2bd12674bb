// Encoding names and the decoder/encoder factories.

#include <fmt/format.h>

#include "codec_impl.hpp"
#include "evrace/events/codec.hpp"

namespace evrace::events {

std::optional<Encoding> parse_encoding(std::string_view name) {
  if (name == "mono") return Encoding::Mono;
  if (name == "evt3") return Encoding::Evt3;
  if (name == "libcaer") return Encoding::Libcaer;
  return std::nullopt;
}

std::string_view encoding_name(Encoding encoding) {
  switch (encoding) {
    case Encoding::Mono: return "mono";
    case Encoding::Evt3: return "evt3";
    case Encoding::Libcaer: return "libcaer";
  }
  return "unknown";
}

void DecodeStats::add(const DecodeStats& other) {
  events += other.events;
  out_of_range += other.out_of_range;
  bad_words += other.bad_words;
  time_backwards += other.time_backwards;
  triggers += other.triggers;
  no_time += other.no_time;
  invalid += other.invalid;
}

std::unique_ptr<PacketDecoder> make_decoder(Encoding encoding, Resolution resolution) {
  switch (encoding) {
    case Encoding::Mono: return detail::make_mono_decoder(resolution);
    case Encoding::Evt3: return detail::make_evt3_decoder(resolution);
    case Encoding::Libcaer: return detail::make_libcaer_decoder(resolution);
  }
  throw FormatError(fmt::format("make_decoder: unknown encoding value {}",
                                static_cast<int>(encoding)));
}

std::unique_ptr<PacketEncoder> make_encoder(Encoding encoding) {
  switch (encoding) {
    case Encoding::Mono: return detail::make_mono_encoder();
    case Encoding::Evt3: return detail::make_evt3_encoder();
    case Encoding::Libcaer: break;
  }
  throw FormatError(fmt::format("make_encoder: encoding \"{}\" cannot be encoded (only mono, evt3)",
                                encoding_name(encoding)));
}

}  // namespace evrace::events
