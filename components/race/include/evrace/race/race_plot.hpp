#pragma once
// The race as a picture, like the paper's Fig. 6: a top view (x-y) and a side view (x-z) of the
// room with the gates (frame and opening), the flown path coloured by what the planner had
// (green: a detected gate, orange: holding the last box, grey: searching / no target), gate
// passages (blue dots) and a crash (red cross).

#include <filesystem>

#include "evrace/flightsim/track.hpp"
#include "evrace/race/race_runner.hpp"

namespace evrace::race {

// Throws std::runtime_error naming the file when it cannot be written.
void write_race_plot(const flightsim::Track& track, const RaceResult& result,
                     const std::filesystem::path& png);

}  // namespace evrace::race
