#pragma once
// Compares a capture (bag) with a golden capture message by message, per topic in recorded order,
// with tolerances per field. Decoded comparisons for the types evrace's components emit so far
// (EventPacket: header, metadata and the decoded events; TwistStamped: values; Detection2DArray:
// header, then per detection the box in pixels, the hypotheses' class and score); any other type
// must match byte for byte (after the 4-byte RTPS padding). A failure names the first differing
// message: topic, index, field, both values.

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>

namespace evrace::playback {

struct FieldTolerances {
  int64_t stamp_ns = -1;        // header.stamp; < 0: not compared (host time of the run)
  int64_t event_time_ns = 0;    // decoded event times
  double value_abs = 0;         // floating point fields (twist)
  double box_px = 0;            // Detection2DArray: bbox centre and size [px]
  double score_abs = 0;         // Detection2DArray: hypothesis scores
  bool compare_time_base = true;  // EventPacket.time_base
};

struct Comparison {
  bool equal = true;
  uint64_t messages_compared = 0;
  std::string first_difference;  // "" when equal
};

// tolerances: by topic; topics not listed use `defaults`. Topics present in only one capture
// are a difference.
Comparison compare_captures(const std::filesystem::path& actual, const std::filesystem::path& golden,
                            const FieldTolerances& defaults = {},
                            const std::map<std::string, FieldTolerances>& tolerances = {});

}  // namespace evrace::playback
