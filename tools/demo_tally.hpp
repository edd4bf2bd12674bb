#pragma once
// The viewer side's bookkeeping of `evrace demo`, on the main thread: every detection message is
// mapped to its window's sensor time, scored against the simulator's truth (demo_truth.hpp) and,
// with pictures on, drawn into the video and (for a few windows spread over the run) the contact
// sheet.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <vector>

#include "demo_truth.hpp"
#include "evrace/events/window.hpp"
#include "demo_viewer.hpp"
#include "evrace/viz/event_image.hpp"

namespace evrace::tools::demo {

struct TallyOptions {
  size_t window_events = events::kDefaultWindowEvents;
  double duration_s = 10;         // planned run, to spread the contact sheet's windows
  bool pictures = true;
  std::filesystem::path video;    // with pictures: the .avi (opened at construction)
  int scale = 2;                  // picture enlargement
  size_t sheet_windows = 8;
  uint64_t max_video_frames = 600;  // one per 1 / video_fps of sensor time: 60 s at 10 fps
  double video_fps = 10;
};

struct TallyTotals {
  uint64_t windows = 0;             // detection messages (processed windows)
  uint64_t boxes = 0;
  uint64_t windows_with_gate = 0;   // at least one detection
  uint64_t windows_scored = 0;      // truth known for the window's time
  uint64_t windows_with_truth = 0;  // the simulator saw at least one gate
  uint64_t windows_timed_by_middle = 0;  // truth taken at the window's middle (else at its end)
  uint64_t true_positives = 0, false_positives = 0, missed = 0;
  std::vector<double> latency_ms;   // end to end: receive - stamp (the last event's due time)
  std::vector<double> pipeline_ms;  // detection received - the window's last packet received
};

class DemoTally {
 public:
  // Throws std::runtime_error naming the video path when it cannot be opened.
  DemoTally(const TallyOptions& options, events::Resolution resolution);

  // run_s: seconds since streaming began (which contact-sheet slot a window may fill).
  void add(const DetectionSample& sample, const DemoViewer& viewer, TruthTrack& truth, double run_s);
  void finish();  // closes the video

  const TallyTotals& totals() const { return totals_; }
  // The latest window (for the status line and the terminal picture).
  const std::optional<DetectionSample>& last() const { return last_; }
  // The latest window's events, still in the viewer's ring (empty before the first window).
  std::vector<events::Event> last_events(const DemoViewer& viewer) const;
  std::vector<viz::Image> sheet_tiles() const;
  uint64_t video_frames() const { return video_ ? video_->frames() : 0; }

 private:
  TallyOptions options_;
  events::Resolution resolution_;
  TallyTotals totals_;
  std::optional<DetectionSample> last_;
  std::optional<int64_t> last_t_end_ns_;    // sensor time of the latest window's last event
  std::optional<int64_t> last_frame_t_ns_;  // ... of the latest video frame
  std::vector<std::optional<viz::Image>> sheet_;
  std::vector<bool> sheet_has_gate_;
  std::unique_ptr<viz::VideoWriter> video_;
};

}  // namespace evrace::tools::demo
