#pragma once
// The whole detector without DDS: events in, one WindowResult per completed window out, with the
// recurrent state carried across windows and reset where a sequence breaks (time jump, new
// resolution, break_sequence()). Used by `evrace detect RECORDING` and by the tests; the live
// node runs the same two halves (WindowAssembler, WindowInference) on two threads.
// Same input, model and thread count: bit-identical results.

#include <span>
#include <vector>

#include "evrace/detector/detector_config.hpp"
#include "evrace/detector/detector_model.hpp"
#include "evrace/detector/window_assembler.hpp"
#include "evrace/detector/window_inference.hpp"

namespace evrace::detector {

class DetectionPipeline {
 public:
  // model must outlive the pipeline. confidence_threshold: the live or the offline one.
  DetectionPipeline(DetectorModel& model, const DetectorConfig& config, double confidence_threshold,
                    bool reset_on_time_jump = true);

  // Events in time order from a sensor of resolution `sensor`; returns the results of the
  // windows they complete (possibly none).
  std::vector<WindowResult> push(std::span<const events::Event> events, events::Resolution sensor);
  void break_sequence() { assembler_.break_sequence(); }
  // Drops the trailing partial window; returns its event count.
  size_t finish() { return assembler_.finish(); }
  // Zeroes the state and starts a new sequence (pending events are discarded).
  void reset();

  const AssemblerCounters& counters() const { return assembler_.counters(); }
  WindowInference& inference() { return inference_; }

 private:
  WindowAssembler assembler_;
  WindowInference inference_;
  std::vector<WindowJob> jobs_;
};

nn::DecodeOptions decode_options(const DetectorConfig& config, double confidence_threshold);
// The parameters as they run with this model: apply_model_contract() with the model's contract
// (window size, plane mapping and thresholds from the model file unless set explicitly).
DetectorConfig resolve_config(DetectorConfig config, const DetectorModel& model);

}  // namespace evrace::detector
