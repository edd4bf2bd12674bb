#include "demo_tally.hpp"

#include <algorithm>
#include <cmath>

#include "demo_pictures.hpp"

namespace evrace::tools::demo {

namespace {
constexpr int64_t kKeepTruthNs = 2'000'000'000;  // truth kept behind the latest window
}

DemoTally::DemoTally(const TallyOptions& options, events::Resolution resolution)
    : options_(options), resolution_(resolution) {
  if (!options_.pictures) return;
  sheet_.resize(options_.sheet_windows);
  sheet_has_gate_.resize(options_.sheet_windows, false);
  video_ = std::make_unique<viz::VideoWriter>(options_.video, options_.video_fps,
                                              resolution.width * static_cast<uint32_t>(options_.scale),
                                              resolution.height * static_cast<uint32_t>(options_.scale));
}

void DemoTally::add(const DetectionSample& sample, const DemoViewer& viewer, TruthTrack& truth, double run_s) {
  TallyTotals& t = totals_;
  ++t.windows;
  t.boxes += sample.detections.size();
  if (!sample.detections.empty()) ++t.windows_with_gate;
  t.latency_ms.push_back(static_cast<double>(sample.receive_ns - sample.stamp_ns) * 1e-6);
  last_ = sample;

  // No decoded packet yet cannot happen for a published window, but then nothing can be mapped.
  const std::optional<int64_t> offset = viewer.host_offset_ns();
  if (!offset) return;
  const int64_t t_end_ns = sample.stamp_ns - *offset;
  last_t_end_ns_ = t_end_ns;
  if (const std::optional<int64_t> arrived = viewer.received_at(t_end_ns)) {
    t.pipeline_ms.push_back(static_cast<double>(sample.receive_ns - *arrived) * 1e-6);
  }
  // The truth at the window's middle time (SPEC.md section 5), where the viewer still holds the
  // window's first event; else at its end.
  const std::optional<int64_t> t_first_ns = viewer.window_start(t_end_ns, options_.window_events);
  const int64_t t_mid_ns = t_first_ns ? *t_first_ns + (t_end_ns - *t_first_ns) / 2 : t_end_ns;
  if (t_first_ns) ++t.windows_timed_by_middle;
  const std::optional<std::vector<events::Box>> boxes = truth.at(t_mid_ns);
  if (boxes) {
    ++t.windows_scored;
    if (!boxes->empty()) ++t.windows_with_truth;
    const WindowAgreement a = match_window(sample.detections, *boxes);
    t.true_positives += a.true_positives;
    t.false_positives += a.false_positives;
    t.missed += a.missed;
  }
  truth.forget_before(t_end_ns - kKeepTruthNs);
  if (!options_.pictures) return;

  // Drawing costs more than a window of a small network: only the windows that go into a picture
  // are drawn, one video frame per 1 / fps of sensor time (the video plays in real time).
  const auto frame_ns = static_cast<int64_t>(1e9 / options_.video_fps);
  const bool to_video = video_->frames() < options_.max_video_frames &&
                        (!last_frame_t_ns_ || t_end_ns - *last_frame_t_ns_ >= frame_ns);
  // Slot k covers [k, k + 1) * duration / slots; it keeps its first window, or the first one
  // with a detection once one comes.
  const double slot_s = options_.duration_s / static_cast<double>(sheet_.size());
  const auto slot = static_cast<size_t>(std::max(0.0, std::floor(run_s / slot_s)));
  const bool to_sheet = slot < sheet_.size() &&
                        (!sheet_[slot] || (!sheet_has_gate_[slot] && !sample.detections.empty()));
  if (!to_video && !to_sheet) return;
  const std::vector<events::Box> no_truth;
  const viz::Image image = draw_window(viewer.events_before(t_end_ns, options_.window_events), resolution_,
                                       sample.detections, boxes ? *boxes : no_truth, options_.scale);
  if (to_video) {
    video_->write(image);
    last_frame_t_ns_ = t_end_ns;
  }
  if (to_sheet) {
    sheet_[slot] = image;
    sheet_has_gate_[slot] = !sample.detections.empty();
  }
}

void DemoTally::finish() {
  if (video_) video_->close();
}

std::vector<events::Event> DemoTally::last_events(const DemoViewer& viewer) const {
  if (!last_t_end_ns_) return {};
  return viewer.events_before(*last_t_end_ns_, options_.window_events);
}

std::vector<viz::Image> DemoTally::sheet_tiles() const {
  std::vector<viz::Image> tiles;
  for (const auto& s : sheet_) {
    if (s) tiles.push_back(*s);
  }
  return tiles;
}

}  // namespace evrace::tools::demo
