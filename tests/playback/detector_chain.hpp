#pragma once
// The detector's playback chain: an EventPacket capture played (afap, reliable) into a
// DetectorNode running a tiny, seeded random network (so no trained model is needed), its
// Detection2DArray output recorded. The node runs with window_queue lossless, so every window
// is processed and the output is deterministic.
// tests/playback/golden/detector_tiny_synthetic is this chain over driver_synthetic_evt3
// (regenerate: playback_make_golden --detector <folder>).

#include <cstdint>
#include <filesystem>

#include "evrace/core/participant.hpp"

namespace evrace::playback {

inline constexpr const char* kDetectionsTopic = "/detector/detections";

// Returns the number of Detection2DArray messages recorded.
uint64_t record_detector_capture(const std::filesystem::path& events_capture,
                                 const std::filesystem::path& output,
                                 const core::ParticipantOptions& participant);

}  // namespace evrace::playback
