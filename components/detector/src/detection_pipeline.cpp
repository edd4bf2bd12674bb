#include "evrace/detector/detection_pipeline.hpp"

namespace evrace::detector {

nn::DecodeOptions decode_options(const DetectorConfig& config, double confidence_threshold) {
  nn::DecodeOptions d;
  d.confidence_threshold = confidence_threshold;
  d.nms_iou_threshold = config.nms_iou;
  return d;
}

DetectorConfig resolve_config(DetectorConfig config, const DetectorModel& model) {
  apply_model_contract(config, model.contract(), model.source());
  return config;
}

DetectionPipeline::DetectionPipeline(DetectorModel& model, const DetectorConfig& config,
                                     double confidence_threshold, bool reset_on_time_jump)
    : assembler_(config.window_events, config.max_gap_ns(), reset_on_time_jump),
      inference_(model, config.mapping_mode(), decode_options(config, confidence_threshold)) {
  if (model.contract().from_file) check_window_events(model.contract(), config.window_events, model.source());
}

std::vector<WindowResult> DetectionPipeline::push(std::span<const events::Event> events,
                                                  events::Resolution sensor) {
  jobs_.clear();
  assembler_.push(events, sensor, 0, jobs_);
  std::vector<WindowResult> results;
  results.reserve(jobs_.size());
  for (const WindowJob& job : jobs_) results.push_back(inference_.run(job));
  return results;
}

void DetectionPipeline::reset() {
  assembler_.break_sequence();
  inference_.reset_state();
}

}  // namespace evrace::detector
