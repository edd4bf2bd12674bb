#pragma once
// What `evrace race` and `evrace bench race` share: the gate source by name ("detector": the
// shipped or a given model through the detector's one inference path; "oracle": the simulator's
// truth), and the race's JSON summary.

#include <memory>
#include <string>

#include <nlohmann/json.hpp>

#include "evrace/detector/detector_config.hpp"
#include "evrace/detector/detector_model.hpp"
#include "evrace/race/gate_source.hpp"
#include "evrace/race/race_runner.hpp"

namespace evrace::tools {

struct GateSourceChoice {
  std::string gates = "detector";  // "detector" or "oracle"
  std::string model;               // "" = the shipped model
  int threads = 1;
};

// Makes a fresh gate source per race from what is loaded once (the model: a race's first window
// starts a sequence, so the recurrent state never carries from one race to the next). The
// constructor throws std::runtime_error naming the model file, std::invalid_argument for an
// unknown source name.
class GateSourceFactory {
 public:
  explicit GateSourceFactory(const GateSourceChoice& choice);
  std::unique_ptr<race::GateSource> make();
  const std::string& description() const { return description_; }  // model file, thresholds

 private:
  bool oracle_ = false;
  std::unique_ptr<detector::DetectorModel> model_;
  detector::DetectorConfig config_;
  std::string description_;
};

nlohmann::json race_json(const race::RaceResult& result);

}  // namespace evrace::tools
