#pragma once
// The race as the event camera saw it: an MJPG .avi of the event frames (the last
// `frame_events` events at each frame), with the detector's boxes (green, with scores), the
// planner's target (orange; labelled "held" while holding) and the camera's truth (grey).
// Frames come at `fps` of sim time. Thread-safe: the DDS listeners hand over boxes, the flight
// simulator's worker adds events; frames are drawn and encoded on a thread of their own (a
// queue of max_queued frames; when the encoder falls behind, frames are dropped and counted, so
// the real-time loop never waits for the video).

#include <cstdint>
#include <deque>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <span>
#include <thread>
#include <condition_variable>
#include <vector>

#include "evrace/events/boxes.hpp"
#include "evrace/events/event.hpp"

namespace evrace::viz {
class VideoWriter;
}

namespace evrace::flightsim {

struct RaceVideoOptions {
  double fps = 15;               // frames per second of sim time
  size_t frame_events = 10'000;  // events drawn per frame (the detector's window)
  int scale = 2;                 // sensor pixel -> image pixels
  size_t max_queued = 16;        // frames waiting for the encoder
};

struct VideoBox {  // sensor pixels, top-left corner and size
  float x = 0, y = 0, w = 0, h = 0;
  float score = -1;
};

class RaceVideo {
 public:
  // Opens the file. Throws std::runtime_error naming it when it cannot be written.
  RaceVideo(const std::filesystem::path& path, events::Resolution resolution, RaceVideoOptions options = {});
  ~RaceVideo();
  RaceVideo(const RaceVideo&) = delete;
  RaceVideo& operator=(const RaceVideo&) = delete;

  void set_detections(std::vector<VideoBox> boxes);
  // The planner's target; held = the box is the last one seen (holding), nullopt = searching.
  void set_target(std::optional<VideoBox> box, bool held);
  // The camera's output since the last call; a frame is written when one is due at t_ns.
  void add(std::span<const events::Event> events, std::span<const events::Box> truth, int64_t t_ns);
  void close();  // writes the queued frames, joins the encoder; idempotent
  uint64_t frames() const;
  uint64_t dropped_frames() const;
  const std::filesystem::path& path() const { return path_; }

 private:
  struct Frame {
    std::vector<events::Event> events;
    std::vector<events::Box> truth;
    std::vector<VideoBox> detections;
    std::optional<VideoBox> target;
    bool target_held = false;
  };
  void encode_loop();
  void write_frame(const Frame& frame);

  std::filesystem::path path_;
  events::Resolution resolution_;
  RaceVideoOptions options_;
  std::unique_ptr<viz::VideoWriter> writer_;
  mutable std::mutex mutex_;
  std::deque<events::Event> recent_;
  std::vector<events::Box> truth_;
  std::vector<VideoBox> detections_;
  std::optional<VideoBox> target_;
  bool target_held_ = false;
  int64_t next_frame_ns_ = 0;
  int64_t period_ns_ = 0;
  std::deque<Frame> queue_;
  std::condition_variable queue_cv_;
  bool closing_ = false;
  uint64_t dropped_ = 0;
  uint64_t written_ = 0;
  std::thread encoder_;
};

}  // namespace evrace::flightsim
