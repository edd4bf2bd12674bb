#include "evrace/flightsim/race_video.hpp"

#include <cmath>
#include <stdexcept>

#include "evrace/viz/event_image.hpp"

namespace evrace::flightsim {

RaceVideo::RaceVideo(const std::filesystem::path& path, events::Resolution resolution, RaceVideoOptions options)
    : path_(path), resolution_(resolution), options_(options) {
  if (!(options.fps > 0 && options.fps <= 240) || options.frame_events < 1 || options.scale < 1 ||
      options.scale > 16) {
    throw std::invalid_argument("race video: fps must be 0..240, frame_events >= 1, scale 1..16");
  }
  period_ns_ = static_cast<int64_t>(std::llround(1e9 / options.fps));
  writer_ = std::make_unique<viz::VideoWriter>(path, options.fps, resolution.width * static_cast<uint32_t>(options.scale),
                                               resolution.height * static_cast<uint32_t>(options.scale));
  encoder_ = std::thread([this] { encode_loop(); });
}

RaceVideo::~RaceVideo() {
  try {
    close();
  } catch (const std::exception&) {  // never from a destructor
  }
}

void RaceVideo::set_detections(std::vector<VideoBox> boxes) {
  std::lock_guard lock(mutex_);
  detections_ = std::move(boxes);
}

void RaceVideo::set_target(std::optional<VideoBox> box, bool held) {
  std::lock_guard lock(mutex_);
  target_ = box;
  target_held_ = held;
}

void RaceVideo::add(std::span<const events::Event> events, std::span<const events::Box> truth, int64_t t_ns) {
  std::lock_guard lock(mutex_);
  if (closing_) return;
  recent_.insert(recent_.end(), events.begin(), events.end());
  while (recent_.size() > options_.frame_events) recent_.pop_front();
  if (!truth.empty()) {  // the newest label tick's boxes
    truth_.clear();
    for (const events::Box& b : truth) {
      if (b.t_us == truth.back().t_us) truth_.push_back(b);
    }
  }
  while (t_ns >= next_frame_ns_) {
    next_frame_ns_ += period_ns_;
    if (queue_.size() >= options_.max_queued) {
      ++dropped_;
      continue;
    }
    queue_.push_back({std::vector<events::Event>(recent_.begin(), recent_.end()), truth_, detections_, target_,
                      target_held_});
    queue_cv_.notify_one();
  }
}

void RaceVideo::encode_loop() {
  std::unique_lock lock(mutex_);
  for (;;) {
    queue_cv_.wait(lock, [this] { return closing_ || !queue_.empty(); });
    if (queue_.empty()) return;  // closing, and everything written
    Frame frame = std::move(queue_.front());
    queue_.pop_front();
    lock.unlock();
    bool ok = true;
    try {
      write_frame(frame);
    } catch (const std::exception&) {
      ok = false;
    }
    lock.lock();
    ++(ok ? written_ : dropped_);
  }
}

void RaceVideo::write_frame(const Frame& f) {
  viz::Image image = viz::upscale(viz::event_image(f.events, resolution_), options_.scale);
  std::vector<viz::LabeledBox> boxes;
  for (const events::Box& b : f.truth) boxes.push_back({b.x, b.y, b.w, b.h, "", -1, {150, 150, 150}});
  for (const VideoBox& b : f.detections) boxes.push_back({b.x, b.y, b.w, b.h, "", b.score, {0, 160, 0}});
  if (f.target) {
    // Orange; labelled only while held (a tracked target lies on its detection, whose score
    // label would be overwritten).
    boxes.push_back({f.target->x, f.target->y, f.target->w, f.target->h, f.target_held ? "held" : "", -1,
                     {0, 140, 255}});
  }
  viz::draw_boxes(image, boxes, static_cast<float>(options_.scale));
  writer_->write(image);  // only this thread writes
}

void RaceVideo::close() {
  {
    std::lock_guard lock(mutex_);
    closing_ = true;
  }
  queue_cv_.notify_all();
  if (encoder_.joinable()) encoder_.join();
  if (writer_) writer_->close();
}

uint64_t RaceVideo::frames() const {
  std::lock_guard lock(mutex_);
  return written_;
}

uint64_t RaceVideo::dropped_frames() const {
  std::lock_guard lock(mutex_);
  return dropped_;
}

}  // namespace evrace::flightsim
