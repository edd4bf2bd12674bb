#include "evrace/train/evaluator.hpp"

#include <algorithm>
#include <cmath>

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

EvalReport evaluate(DetectorModel& model, const std::vector<Recording>& recordings, const EvalOptions& options,
                    nn::ThreadPool* pool_ptr, const std::string& label, const std::function<void(uint64_t)>& progress) {
  EvalReport report;
  report.model = label;
  const nn::YoloGeometry g = model.geometry();
  const nn::RunOptions run{false, false, pool_ptr};
  uint64_t done = 0;
  LabeledWindow w;
  std::vector<double> ranks;
  for (const Recording& rec : recordings) {
    RecordingWindowReader reader(rec, options.windows);
    RecordingScore score;
    score.stem = rec.stem;
    score.light = rec.light;
    bool first = true;
    while ((options.max_windows_per_recording == 0 ||
            static_cast<uint64_t>(score.windows) < options.max_windows_per_recording) &&
           reader.next(w)) {
      const nn::Tensor x = make_batch_input({&w.events}, {&reader.mapping()});
      const nn::Tensor y = model.forward(x, {first}, run);
      first = false;
      ++score.windows;
      ++done;
      if (progress) progress(done);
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
      score.detections.insert(score.detections.end(), matched.begin(), matched.end());
      score.result.truth_boxes += static_cast<int64_t>(truth.size());
    }
    const int64_t truth = score.result.truth_boxes;
    score.result = average_precision(score.detections, truth);
    report.windows += score.windows;
    report.recordings.push_back(std::move(score));
  }
  std::vector<const RecordingScore*> all;
  std::map<std::string, std::vector<const RecordingScore*>> by_light;
  double ap_sum = 0.0;
  int with_truth = 0;
  for (const RecordingScore& s : report.recordings) {
    all.push_back(&s);
    by_light[light_group(s.light)].push_back(&s);
    if (s.result.truth_boxes > 0) {
      ap_sum += s.result.ap;
      ++with_truth;
    }
  }
  report.overall = pool(all);
  report.mean_recording_ap = with_truth > 0 ? ap_sum / with_truth : std::nan("");
  for (const auto& [group, scores] : by_light) report.per_light[group] = pool(scores);
  return report;
}

}  // namespace evrace::train
