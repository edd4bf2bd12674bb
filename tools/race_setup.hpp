#pragma once
// What `evrace race` and `evrace bench race` share: the gate source by name ("detector": the
// shipped or a given model through the detector's one inference path; "oracle": the simulator's
// truth), and the race's JSON summary.

#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "evrace/detector/detector_model.hpp"
#include "evrace/race/gate_source.hpp"
#include "evrace/race/race_runner.hpp"

namespace evrace::tools {

struct GateSourceChoice {
  std::string gates = "detector";  // "detector" or "oracle"
  std::string model;               // "" = the shipped model
  int threads = 1;
};

// A gate source and what it owns (the loaded model). Throws std::runtime_error naming the model
// file, std::invalid_argument for an unknown source name.
struct OwnedGateSource {
  std::unique_ptr<detector::DetectorModel> model;
  std::unique_ptr<race::GateSource> source;
  std::string description;  // for the log: model file, thresholds
};
OwnedGateSource make_gate_source(const GateSourceChoice& choice);

nlohmann::json race_json(const race::RaceResult& result);

}  // namespace evrace::tools
