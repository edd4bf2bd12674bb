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
  uint64_t no_time = 0;         // events dropped because the stream time was not known yet (evt3)
  uint64_t invalid = 0;         // events the source marked invalid (libcaer valid bit clear)
  void add(const DecodeStats& other);
  uint64_t dropped() const { return out_of_range + time_backwards + no_time + invalid; }
};

// An external trigger edge (evt3 EXT_TRIGGER word).
struct TriggerEvent {
  int64_t t_ns = 0;
  uint8_t id = 0;     // trigger channel (bits 8-11)
  uint8_t value = 0;  // edge: 1 = rising, 0 = falling
};

class PacketDecoder {
 public:
  virtual ~PacketDecoder() = default;
  // Decodes one EventPacket payload and appends the events to out. time_base_ns is the packet's
  // time_base field. Decoders are stateful (evt3 keeps the time base and wrap count across packets).
  // Event times: mono = time_base + dt; libcaer = time_base + 1000 * timestamp (+ rollovers);
  // evt3 = sensor time (us since the stream's first TIME_HIGH loop, x1000), time_base ignored,
  // as event_camera_codecs does. Details and drop rules: components/events/README.md "Codecs".
  virtual DecodeStats decode(std::span<const uint8_t> payload, uint64_t time_base_ns,
                             std::vector<Event>& out) = 0;
  virtual void reset() = 0;  // forget state carried across packets (new stream)
  // Where decoders that see trigger words append them (nullptr: count only). Not owned.
  void set_trigger_output(std::vector<TriggerEvent>* triggers) { triggers_ = triggers; }

 protected:
  std::vector<TriggerEvent>* triggers_ = nullptr;
};

// resolution: events outside it are dropped and counted; {0,0} disables the check.
std::unique_ptr<PacketDecoder> make_decoder(Encoding encoding, Resolution resolution);

class PacketEncoder {
 public:
  virtual ~PacketEncoder() = default;
  // Encodes events (non-decreasing time) into payload (replaced) and returns the packet's
  // time_base in ns. Throws FormatError for events that the encoding cannot represent.
  virtual uint64_t encode(std::span<const Event> events, std::vector<uint8_t>& payload) = 0;
  virtual void reset() {}  // new stream (evt3 keeps the last time across packets)
};

// Only mono and evt3 can be encoded; libcaer throws FormatError.
std::unique_ptr<PacketEncoder> make_encoder(Encoding encoding);

}  // namespace evrace::events
