#include "evrace/train/evaluator.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <mutex>
#include <thread>

#include "evrace/detector/window_inference.hpp"

namespace evrace::train {

namespace {

ApResult pool(const std::vector<const RecordingScore*>& scores) {
  std::vector<ScoredDetection> all;
  int64_t truth = 0;
  for (const RecordingScore* s : scores) {
    all.insert(all.end(), s->detections.begin(), s->detections.end());
    truth += s->result.truth_boxes;
  }
  return average_precision(std::move(all), truth);
}

// Truth boxes clipped to the sensor as the detector clips its boxes; boxes with nothing left
// inside are not truth.
std::vector<nn::Box> sensor_truth(const std::vector<events::Box>& truth, events::Resolution sensor) {
  const double width = sensor.width;
  const double height = sensor.height;
  std::vector<nn::Box> out;
  for (const events::Box& t : truth) {
    const double x0 = std::clamp<double>(t.x, 0.0, width);
    const double y0 = std::clamp<double>(t.y, 0.0, height);
    const double x1 = std::clamp<double>(static_cast<double>(t.x) + t.w, 0.0, width);
    const double y1 = std::clamp<double>(static_cast<double>(t.y) + t.h, 0.0, height);
    if (x1 > x0 && y1 > y0) out.push_back({y0, x0, y1 - y0, x1 - x0});
  }
  return out;
}

// One recording from its start (state reset), every window in order, through the detector's path.
RecordingScore score_recording(detector::DetectorModel& model, const Recording& rec, const EvalOptions& options,
                               const std::function<void()>& window_done) {
  if (model.contract().from_file) {
    detector::check_window_events(model.contract(), options.windows.window_events, model.source());
  }
  RecordingWindowReader reader(rec, options.windows);
  detector::WindowInference inference(model, options.windows.mapping,
                                      {options.confidence_threshold, options.nms_iou_threshold});
  RecordingScore score;
  score.sizes = size_bins();
  score.stem = rec.stem;
  score.light = rec.light;
  LabeledWindow w;
  detector::WindowJob job;
  job.sensor = reader.mapping().sensor();
  while ((options.max_windows_per_recording == 0 ||
          static_cast<uint64_t>(score.windows) < options.max_windows_per_recording) &&
         reader.next(w)) {
    job.events = std::move(w.events);
    job.index = w.index;
    job.first_t_ns = w.first_t_us * 1000;
    job.last_t_ns = w.last_t_us * 1000;
    job.reset_before = score.windows == 0;
    const detector::WindowResult result = inference.run(job);
    ++score.windows;
    if (window_done) window_done();
    // Reference: a window without truth is never scored (the state still advances).
    if (options.reference_compatible && w.truth.empty()) continue;
    ++score.scored_windows;
    std::vector<nn::Box> boxes;
    std::vector<double> ranks;
    for (const detector::SensorDetection& d : result.detections) {
      boxes.push_back({d.y, d.x, d.h, d.w});
      // The reference ranked by the raw class logit, evrace by the confidence.
      ranks.push_back(options.reference_compatible ? static_cast<double>(d.class_logit) : static_cast<double>(d.score));
    }
    const std::vector<nn::Box> truth = sensor_truth(w.truth, job.sensor);
    std::vector<ScoredDetection> matched = match_detections(boxes, ranks, truth, options.match_iou_threshold);
    tally_sizes(score.sizes, boxes, matched, truth);
    score.detections.insert(score.detections.end(), matched.begin(), matched.end());
    score.result.truth_boxes += static_cast<int64_t>(truth.size());
  }
  const int64_t truth = score.result.truth_boxes;
  score.result = average_precision(score.detections, truth);
  return score;
}

// The pooled figures of the recordings' scores, in recording order.
EvalReport summarize(std::vector<RecordingScore> scores, const std::string& label) {
  EvalReport report;
  report.model = label;
  report.recordings = std::move(scores);
  std::vector<const RecordingScore*> all;
  std::map<std::string, std::vector<const RecordingScore*>> by_light;
  double ap_sum = 0.0;
  int with_truth = 0;
  for (const RecordingScore& s : report.recordings) {
    report.windows += s.windows;
    add_sizes(report.sizes, s.sizes);
    all.push_back(&s);
    by_light[light_group(s.light)].push_back(&s);
    if (s.result.truth_boxes > 0) {
      ap_sum += s.result.ap;
      ++with_truth;
    }
  }
  report.overall = pool(all);
  report.mean_recording_ap = with_truth > 0 ? ap_sum / with_truth : std::nan("");
  for (const auto& [group, group_scores] : by_light) report.per_light[group] = pool(group_scores);
  return report;
}

}  // namespace

EvalReport evaluate(detector::DetectorModel& model, const std::vector<Recording>& recordings,
                    const EvalOptions& options, const std::string& label, const std::function<void(uint64_t)>& progress) {
  uint64_t done = 0;
  const std::function<void()> window_done = [&] {
    if (progress) progress(++done);
  };
  std::vector<RecordingScore> scores;
  for (const Recording& rec : recordings) scores.push_back(score_recording(model, rec, options, window_done));
  return summarize(std::move(scores), label);
}

int evaluation_workers(int threads, size_t recordings) {
  return static_cast<int>(std::max<size_t>(1, std::min(static_cast<size_t>(std::max(threads, 1)), recordings)));
}

EvalReport evaluate_parallel(const DetectorFactory& make_model, const std::vector<Recording>& recordings,
                             const EvalOptions& options, int threads, const std::string& label,
                             const std::function<void(uint64_t)>& progress) {
  const int workers = evaluation_workers(threads, recordings.size());
  const int engine_threads = std::max(1, threads / workers);
  // The models are built here, one after the other (loading reads the file); the workers only
  // run them.
  std::vector<std::unique_ptr<detector::DetectorModel>> models;
  models.reserve(static_cast<size_t>(workers));
  for (int k = 0; k < workers; ++k) models.push_back(make_model(engine_threads));
  std::vector<RecordingScore> scores(recordings.size());
  std::atomic<size_t> next{0};
  std::atomic<bool> failed{false};
  std::mutex progress_mutex;
  uint64_t done = 0;
  const std::function<void()> window_done = [&] {
    if (!progress) return;
    const std::lock_guard<std::mutex> lock(progress_mutex);
    progress(++done);
  };
  std::vector<std::exception_ptr> errors(static_cast<size_t>(workers));
  auto work = [&](int k) {
    try {
      for (size_t i = next++; i < recordings.size() && !failed; i = next++) {
        scores[i] = score_recording(*models[static_cast<size_t>(k)], recordings[i], options, window_done);
      }
    } catch (...) {
      errors[static_cast<size_t>(k)] = std::current_exception();
      failed = true;
    }
  };
  std::vector<std::thread> pool_threads;
  for (int k = 1; k < workers; ++k) pool_threads.emplace_back(work, k);
  work(0);
  for (std::thread& t : pool_threads) t.join();
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
  return summarize(std::move(scores), label);
}

}  // namespace evrace::train
