#pragma once
// Runs a chain of components over DDS and records its outputs, as fast as determinism allows:
// every endpoint reliable (KEEP_ALL, blocking), the recorder subscribed and matched before the
// chain starts, and the run ends when the chain has finished and the recorder has written every
// message the chain reported (or nothing new arrived for `idle_timeout`).

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "evrace/core/participant.hpp"

namespace evrace::playback {

struct ChainRun {
  std::filesystem::path output;        // bag folder written by the recorder (must not exist)
  std::vector<std::string> topics;     // recorded topics (the chain's outputs)
  core::ParticipantOptions participant;  // domain, QoS file (node name is set here)
  // Creates the chain's writers; called before recording starts so discovery can match them.
  std::function<void()> prepare;
  // Runs the chain to its end; returns how many messages it published on `topics` (0: unknown,
  // then the run ends after idle_timeout without new messages).
  std::function<uint64_t()> run;
  std::chrono::milliseconds idle_timeout{500};
  std::chrono::milliseconds match_timeout{10000};
};

// Returns the number of messages recorded. Throws std::runtime_error when the recorder does not
// see every topic within match_timeout, or on a recorder failure.
uint64_t record_chain(const ChainRun& run);

// The driver's playback capture: DriverNode with the embedded synthetic gate stream (seed 7,
// 200 kev/s, 50 ms, 1 ms evt3 packets, afap, reliable) recorded on /event_camera/events.
// tests/playback/golden/driver_synthetic_evt3 is its output (regenerate: playback_make_golden).
uint64_t record_driver_capture(const std::filesystem::path& output, const core::ParticipantOptions& participant);

// Plays `input` (afap, reliable) and records the same topics: a player -> recorder round trip.
uint64_t replay_capture(const std::filesystem::path& input, const std::filesystem::path& output,
                        const core::ParticipantOptions& participant);

}  // namespace evrace::playback
