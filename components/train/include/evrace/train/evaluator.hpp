#pragma once
// Evaluation (SPEC.md section 7): the detector's own WindowInference (the path that flies: plane
// mapping, forward, decode, NMS, boxes mapped to sensor pixels and clipped to the sensor) runs
// over every window of each recording in order (state advancing, reset at each recording start);
// detections are matched per window at IoU >= 0.5 against the window's truth (clipped to the
// sensor too); AP (VOC all-points) per recording and over the pooled detections of all recordings.
//
// Default: every window is scored and detections are ranked by confidence. Reference-compatible
// mode reproduces the authors' code: detections ranked by the raw class logit, and windows
// without truth boxes not scored at all (their false positives are not counted).

#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include <memory>

#include "evrace/detector/detector_model.hpp"
#include "evrace/train/average_precision.hpp"
#include "evrace/train/dataset.hpp"
#include "evrace/train/recording_windows.hpp"

namespace evrace::train {

struct EvalOptions {
  double confidence_threshold = nn::kDefaultConfidenceThreshold;
  double nms_iou_threshold = nn::kDefaultNmsIou;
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

// progress(windows done) after every window. `label` names the model in the report. The model
// runs on its own thread count; its state is reset first.
EvalReport evaluate(detector::DetectorModel& model, const std::vector<Recording>& recordings,
                    const EvalOptions& options, const std::string& label,
                    const std::function<void(uint64_t)>& progress = {});

// The same report, bit for bit, with the recordings spread over evaluation_workers(threads, n)
// threads: each scores whole recordings (the state runs through a recording in order) with its
// own model from make_model(engine threads), threads / workers engine threads each. A single
// window is too small a task to keep two engine threads busy (1.13x from the second thread),
// whole recordings side by side are not. progress(windows done) is called from the workers, one
// call at a time. The first error of a worker (a corrupt recording) is rethrown here.
using DetectorFactory = std::function<std::unique_ptr<detector::DetectorModel>(int engine_threads)>;
EvalReport evaluate_parallel(const DetectorFactory& make_model, const std::vector<Recording>& recordings,
                             const EvalOptions& options, int threads, const std::string& label,
                             const std::function<void(uint64_t)>& progress = {});
// min(threads, recordings), at least 1.
int evaluation_workers(int threads, size_t recordings);

}  // namespace evrace::train
