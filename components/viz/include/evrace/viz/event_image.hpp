#pragma once
// Event histograms as pictures: a 2-channel count image (OFF, ON) drawn as 8-bit BGR with boxes,
// written as PNG, or as frames of a short MJPG .avi video. OpenCV stays private to evrace_viz:
// images are plain byte buffers here.
//
// Style (one, documented): white background, ON events blue, OFF events red; a pixel's colour
// moves from white towards blue by min(on / saturation_count, 1) and towards red by
// min(off / saturation_count, 1), so pixels with both polarities turn dark purple.

#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

#include "evrace/events/boxes.hpp"
#include "evrace/events/event.hpp"
#include "evrace/events/histogram.hpp"

namespace evrace::viz {

struct Colour {
  uint8_t b = 0, g = 0, r = 0;
};

// Row-major 8-bit BGR image, 3 bytes per pixel.
struct Image {
  uint32_t width = 0;
  uint32_t height = 0;
  std::vector<uint8_t> bgr;
  Image() = default;
  Image(uint32_t w, uint32_t h, Colour fill = {255, 255, 255});
  Colour at(uint32_t x, uint32_t y) const {
    const size_t i = (static_cast<size_t>(y) * width + x) * 3;
    return {bgr[i], bgr[i + 1], bgr[i + 2]};
  }
};

struct EventImageOptions {
  float saturation_count = 2.0f;   // events per pixel and polarity that give the full colour, > 0
  Colour background{255, 255, 255};
  Colour on{200, 80, 0};           // blue (BGR)
  Colour off{0, 0, 220};           // red
};

// From an events::Histogram (channel 0 = OFF, 1 = ON). Throws std::invalid_argument for a
// non-positive saturation_count.
Image event_image(const events::Histogram& histogram, const EventImageOptions& options = {});
// From events; events outside the resolution are skipped.
Image event_image(std::span<const events::Event> events, events::Resolution resolution,
                  const EventImageOptions& options = {});

// Nearest-neighbour enlargement by an integer factor 1..64 (else std::invalid_argument).
Image upscale(const Image& image, int factor);

struct LabeledBox {
  float x = 0, y = 0, w = 0, h = 0;  // top-left corner and size, sensor pixels
  std::string label;                 // drawn above the box; "" = none
  float score = -1;                  // appended as "0.87" when >= 0
  Colour colour{0, 160, 0};          // green
};

// Draws box outlines and labels; `scale` maps sensor pixels to image pixels (the upscale factor).
void draw_boxes(Image& image, std::span<const LabeledBox> boxes, float scale = 1.0f);
// Truth boxes: label "gate" (class 0) or "class N", score shown when confidence < 1.
std::vector<LabeledBox> labeled(std::span<const events::Box> boxes, Colour colour = {0, 160, 0});

// Writes a PNG; throws std::runtime_error naming the path when it cannot be written.
void write_png(const Image& image, const std::filesystem::path& path);

// A short video of equal-size frames: Motion-JPEG in an .avi container (FFmpeg's encoder through
// OpenCV, else OpenCV's built-in one, which cuts dense frames short). Throws std::runtime_error naming the path when the file
// cannot be opened, or when a frame has a different size.
class VideoWriter {
 public:
  VideoWriter(const std::filesystem::path& path, double fps, uint32_t width, uint32_t height);
  ~VideoWriter();
  VideoWriter(const VideoWriter&) = delete;
  VideoWriter& operator=(const VideoWriter&) = delete;
  void write(const Image& frame);
  void close();  // idempotent
  uint64_t frames() const { return frames_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::filesystem::path path_;
  uint32_t width_, height_;
  uint64_t frames_ = 0;
};

}  // namespace evrace::viz
