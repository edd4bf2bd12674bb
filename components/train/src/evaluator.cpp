#include "evrace/train/evaluator.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <mutex>
#include <thread>

namespace evrace::train {

namespace {

nn::Box to_sensor(const nn::Box& b, const events::PlaneMapping& mapping) {
  const events::PixelBox s = mapping.plane_to_sensor({static_cast<float>(b.col), static_cast<float>(b.row),
                                                      static_cast<float>(b.width), static_cast<float>(b.height)});
  return {s.y, s.x, s.h, s.w};
}

double sigmoid(double x) { return 1.0 / (1.0 + std::exp(-x)); }

ApResult pool(const std::vector<const RecordingScore*>& scores) {
  std::vector<ScoredDetection> all;
  int64_t truth = 0;
  for (const RecordingScore* s : scores) {
    all.insert(all.end(), s->detections.begin(), s->detections.end());
    truth += s->result.truth_boxes;
  }
  return average_precision(std::move(all), truth);
}

}  // namespace

std::vector<nn::Detection> decode_ranked(const float* sample, const nn::YoloGeometry& g, const EvalOptions& options,
                                         std::vector<double>& rank_scores) {
  rank_scores.clear();
  if (!options.reference_compatible) {
    std::vector<nn::Detection> d =
        nn::decode(sample, g.outputs(), g, {options.confidence_threshold, options.nms_iou_threshold});
    for (const nn::Detection& x : d) rank_scores.push_back(x.score);
    return d;
  }
  // The same threshold, crop and NMS as nn::decode; the candidate's index rides in class_id
  // through the NMS so each survivor finds its class logit again.
  std::vector<nn::Detection> candidates;
  std::vector<double> logits;
  for (int32_t r = 0; r < g.grid_rows; ++r)
    for (int32_t c = 0; c < g.grid_cols; ++c)
      for (int32_t j = 0; j < nn::YoloGeometry::kBoxes; ++j) {
        const float* cell = sample + (r * g.grid_cols + c) * nn::YoloGeometry::kCellChannels;
        const double score = sigmoid(cell[8 + j]);
        if (!(score > options.confidence_threshold)) continue;
        const nn::Box b = nn::decode_box(sample, g, r, c, j);
        const double top = std::clamp(b.row, 0.0, static_cast<double>(g.plane_rows));
        const double left = std::clamp(b.col, 0.0, static_cast<double>(g.plane_cols));
        const double bottom = std::clamp(b.row + b.height, 0.0, static_cast<double>(g.plane_rows));
        const double right = std::clamp(b.col + b.width, 0.0, static_cast<double>(g.plane_cols));
        if (bottom <= top || right <= left) continue;
        candidates.push_back({{top, left, bottom - top, right - left}, score, static_cast<int32_t>(logits.size())});
        logits.push_back(cell[10]);
      }
  std::vector<nn::Detection> kept = nn::non_maximum_suppression(std::move(candidates), options.nms_iou_threshold);
  for (nn::Detection& d : kept) {
    rank_scores.push_back(logits[static_cast<size_t>(d.class_id)]);
    d.class_id = 0;
  }
  return kept;
}

namespace {

// One recording from its start (recurrent state reset), every window in order.
RecordingScore score_recording(DetectorModel& model, const Recording& rec, const EvalOptions& options,
                               const nn::RunOptions& run, const std::function<void()>& window_done) {
  const nn::YoloGeometry g = model.geometry();
  RecordingWindowReader reader(rec, options.windows);
  RecordingScore score;
  score.sizes = size_bins();
  score.stem = rec.stem;
  score.light = rec.light;
  LabeledWindow w;
  std::vector<double> ranks;
  bool first = true;
  while ((options.max_windows_per_recording == 0 ||
          static_cast<uint64_t>(score.windows) < options.max_windows_per_recording) &&
         reader.next(w)) {
    const nn::Tensor x = make_batch_input({&w.events}, {&reader.mapping()});
    const nn::Tensor y = model.forward(x, {first}, run);
    first = false;
    ++score.windows;
    if (window_done) window_done();
    // Reference: a window without truth is never scored (the state still advances).
    if (options.reference_compatible && w.labels.empty()) continue;
    ++score.scored_windows;
    std::vector<nn::Detection> dets = decode_ranked(y.values.row(0).data(), g, options, ranks);
    std::vector<nn::Box> boxes, truth;
    for (const nn::Detection& d : dets) boxes.push_back(to_sensor(d.box, reader.mapping()));
    for (const nn::Box& t : w.labels) {
      if (t.height > 0 && t.width > 0) truth.push_back(to_sensor(t, reader.mapping()));
    }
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

EvalReport evaluate(DetectorModel& model, const std::vector<Recording>& recordings, const EvalOptions& options,
                    nn::ThreadPool* pool_ptr, const std::string& label, const std::function<void(uint64_t)>& progress) {
  const nn::RunOptions run{false, false, pool_ptr};
  uint64_t done = 0;
  const std::function<void()> window_done = [&] {
    if (progress) progress(++done);
  };
  std::vector<RecordingScore> scores;
  for (const Recording& rec : recordings) scores.push_back(score_recording(model, rec, options, run, window_done));
  return summarize(std::move(scores), label);
}

int evaluation_workers(int threads, size_t recordings) {
  return static_cast<int>(std::max<size_t>(1, std::min(static_cast<size_t>(std::max(threads, 1)), recordings)));
}

EvalReport evaluate_parallel(const std::function<DetectorModel()>& make_model, const std::vector<Recording>& recordings,
                             const EvalOptions& options, int threads, const std::string& label,
                             const std::function<void(uint64_t)>& progress) {
  const int workers = evaluation_workers(threads, recordings.size());
  const int engine_threads = std::max(1, threads / workers);
  // The models are built here, one after the other (loading reads the file); the workers only
  // run them.
  std::vector<DetectorModel> models;
  models.reserve(static_cast<size_t>(workers));
  for (int k = 0; k < workers; ++k) models.push_back(make_model());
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
      nn::ThreadPool engine(engine_threads);
      const nn::RunOptions run{false, false, &engine};
      for (size_t i = next++; i < recordings.size() && !failed; i = next++) {
        scores[i] = score_recording(models[static_cast<size_t>(k)], recordings[i], options, run, window_done);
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
