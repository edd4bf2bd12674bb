#pragma once
// Evaluation (SPEC.md section 7): the model runs over every window of each recording in order
// (recurrent state advancing, reset at each recording start), detections are decoded (threshold,
// NMS) and matched per window at IoU >= 0.5 in sensor pixels; AP (VOC all-points) per recording
// and over the pooled detections of all recordings.
//
// Default: every window is scored and detections are ranked by confidence. Reference-compatible
// mode reproduces the authors' code: detections ranked by the raw class logit, and windows
// without truth boxes not scored at all (their false positives are not counted).

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "evrace/nn/thread_pool.hpp"
#include "evrace/train/average_precision.hpp"
#include "evrace/train/dataset.hpp"
#include "evrace/train/detector_model.hpp"

namespace evrace::train {

struct EvalOptions {
  double confidence_threshold = 0.3;
  double nms_iou_threshold = 0.1;
  double match_iou_threshold = 0.5;
  bool reference_compatible = false;
  WindowOptions windows;
  uint64_t max_windows_per_recording = 0;  // 0 = all
};

struct RecordingScore {
  std::string stem;
  std::string light;
  int64_t windows = 0;
  int64_t scored_windows = 0;
  ApResult result;                         // this recording alone
  std::vector<ScoredDetection> detections;  // for pooling
  std::vector<SizeBin> sizes;               // recall and precision by box size (sensor px)
};

struct EvalReport {
  std::string model;  // label (file name)
  std::vector<RecordingScore> recordings;
  ApResult overall;                        // AP of the pooled detections of every recording
  double mean_recording_ap = 0.0;          // mean of the per-recording APs (recordings with truth)
  std::map<std::string, ApResult> per_light;  // Table I: by light_group()
  std::vector<SizeBin> sizes;                 // of all recordings (size_bins())
  int64_t windows = 0;
};

// progress(windows done) after every window. `label` names the model in the report.
EvalReport evaluate(DetectorModel& model, const std::vector<Recording>& recordings, const EvalOptions& options,
                    nn::ThreadPool* pool, const std::string& label,
                    const std::function<void(uint64_t)>& progress = {});

// The same report, bit for bit, with the recordings spread over evaluation_workers(threads, n)
// threads: each scores whole recordings (the recurrent state runs through a recording in order)
// with its own model from `make_model` and threads / workers engine threads. A single window is
// too small a task to keep two engine threads busy (1.13x from the second thread), whole
// recordings side by side are not. progress(windows done) is called from the workers, one call
// at a time. The first error of a worker (a corrupt recording) is rethrown here.
EvalReport evaluate_parallel(const std::function<DetectorModel()>& make_model, const std::vector<Recording>& recordings,
                             const EvalOptions& options, int threads, const std::string& label,
                             const std::function<void(uint64_t)>& progress = {});
// min(threads, recordings), at least 1.
int evaluation_workers(int threads, size_t recordings);

// Decodes one output row; rank_scores receive the confidence (default) or the raw class logit
// (reference-compatible). Boxes in plane pixels.
std::vector<nn::Detection> decode_ranked(const float* sample, const nn::YoloGeometry& g, const EvalOptions& options,
                                         std::vector<double>& rank_scores);

}  // namespace evrace::train
