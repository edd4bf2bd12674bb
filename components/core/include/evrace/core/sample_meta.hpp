#pragma once
// What DDS knows about a received sample besides its data (its SampleInfo, without Fast DDS
// headers so that e.g. driver::PacketMonitor can take it).

#include <cstdint>

namespace evrace::core {

// Both stamps are system-clock ns since the Unix epoch (like core::now_ns()): source = when the
// writer wrote the sample, reception = when this reader received it. reception - source is the
// transport-only latency (meaningful on one host or with synchronised clocks).
struct SampleMeta {
  std::int64_t source_timestamp_ns = 0;
  std::int64_t reception_timestamp_ns = 0;
};

}  // namespace evrace::core
