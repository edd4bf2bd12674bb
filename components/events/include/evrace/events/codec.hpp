#pragma once
// EventPacket payload codecs ("mono", "evt3", "libcaer"), as the ROS 2 event camera drivers use them.
// Decoders never throw on bad payload bytes: they skip what cannot be decoded and count it, so a
// live stream keeps running and the drop shows up in diagnostics.

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "evrace/events/event.hpp"

namespace evrace::events {

enum class Encoding { Mono, Evt3, Libcaer };

std::optional<Encoding> parse_encoding(std::string_view name);  // "mono", "evt3", "libcaer"
std::string_view encoding_name(Encoding encoding);

struct DecodeStats {
  uint64_t events = 0;          // events appended
  uint64_t out_of_range = 0;    // events dropped: x/y outside the declared resolution
  uint64_t bad_words = 0;       // words/bytes that could not be decoded (truncated, unknown type)
  uint64_t time_backwards = 0;  // events dropped because time went backwards
  uint64_t triggers = 0;        // external trigger words seen (evt3)
  void add(const DecodeStats& other);
};

class PacketDecoder {
 public:
  virtual ~PacketDecoder() = default;
  // Decodes one EventPacket payload and appends the events to out. time_base_ns is the packet's
  // time_base field. Decoders are stateful (evt3 keeps the time base and wrap count across packets).
  virtual DecodeStats decode(std::span<const uint8_t> payload, uint64_t time_base_ns,
                             std::vector<Event>& out) = 0;
  virtual void reset() = 0;  // forget state carried across packets (new stream)
};

// resolution: events outside it are dropped and counted; {0,0} disables the check.
std::unique_ptr<PacketDecoder> make_decoder(Encoding encoding, Resolution resolution);

class PacketEncoder {
 public:
  virtual ~PacketEncoder() = default;
  // Encodes events (non-decreasing time) into payload (replaced) and returns the packet's
  // time_base in ns. Throws FormatError for events that the encoding cannot represent.
  virtual uint64_t encode(std::span<const Event> events, std::vector<uint8_t>& payload) = 0;
};

// Only mono and evt3 can be encoded.
std::unique_ptr<PacketEncoder> make_encoder(Encoding encoding);

}  // namespace evrace::events
