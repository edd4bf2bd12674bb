#pragma once
// Where the driver's events come from. A recording file, the embedded synthetic gate stream, and
// later the simulator and the bag player all plug in behind this interface.

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "evrace/events/event.hpp"

namespace evrace::driver {

class EventSource {
 public:
  virtual ~EventSource() = default;
  // Sensor size; events never fall outside it.
  virtual events::Resolution resolution() const = 0;
  // Replaces out with up to max_events next events in non-decreasing time; returns false once the
  // source is exhausted (out is then empty). Throws events::FormatError on unrecoverable input.
  virtual bool read(std::vector<events::Event>& out, size_t max_events) = 0;
  // Starts the same stream again from its first event (used for looping).
  virtual void rewind() = 0;
  // Short human-readable description for status lines and diagnostics.
  virtual std::string name() const = 0;
  // Input the source skipped instead of failing (out-of-range events, bad records, ...), all passes.
  virtual uint64_t skipped_events() const { return 0; }
};

}  // namespace evrace::driver
