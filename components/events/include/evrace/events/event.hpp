#pragma once
// The event value type shared by every evrace component.

#include <cstdint>
#include <stdexcept>
#include <string>

namespace evrace::events {

// One change event. Time is kept in nanoseconds so that every wire encoding (mono carries ns,
// evt3/libcaer/files carry us) converts without loss.
struct Event {
  int64_t t_ns = 0;
  uint16_t x = 0;  // pixel column
  uint16_t y = 0;  // pixel row
  uint8_t p = 0;   // polarity: 1 = ON (brighter), 0 = OFF
};

inline bool operator==(const Event& a, const Event& b) {
  return a.t_ns == b.t_ns && a.x == b.x && a.y == b.y && a.p == b.p;
}

struct Resolution {
  uint32_t width = 0;
  uint32_t height = 0;
  bool contains(const Event& e) const { return e.x < width && e.y < height; }
  bool known() const { return width > 0 && height > 0; }
};

inline bool operator==(const Resolution& a, const Resolution& b) {
  return a.width == b.width && a.height == b.height;
}

// Thrown by readers, writers and codecs at configuration time or on a corrupt file.
// The message always names the file (or stream), the byte offset where known, and the bad value.
class FormatError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace evrace::events
