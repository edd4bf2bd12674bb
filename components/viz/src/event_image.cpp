#include "evrace/viz/event_image.hpp"

#include <fmt/core.h>

#include <algorithm>
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <stdexcept>

namespace evrace::viz {

namespace {

uint8_t mix(uint8_t bg, uint8_t on, uint8_t off, float a_on, float a_off) {
  const float v = static_cast<float>(bg) + a_on * (static_cast<float>(on) - static_cast<float>(bg)) +
                  a_off * (static_cast<float>(off) - static_cast<float>(bg));
  return static_cast<uint8_t>(std::lround(std::clamp(v, 0.0f, 255.0f)));
}

Image from_counts(uint32_t width, uint32_t height, const float* off, const float* on,
                  const EventImageOptions& o) {
  if (!(o.saturation_count > 0)) {
    throw std::invalid_argument(
        fmt::format("event image: saturation_count {} must be > 0", o.saturation_count));
  }
  Image img(width, height, o.background);
  const size_t n = static_cast<size_t>(width) * height;
  for (size_t i = 0; i < n; ++i) {
    if (on[i] == 0 && off[i] == 0) continue;
    const float a_on = std::min(on[i] / o.saturation_count, 1.0f);
    const float a_off = std::min(off[i] / o.saturation_count, 1.0f);
    uint8_t* px = img.bgr.data() + i * 3;
    px[0] = mix(o.background.b, o.on.b, o.off.b, a_on, a_off);
    px[1] = mix(o.background.g, o.on.g, o.off.g, a_on, a_off);
    px[2] = mix(o.background.r, o.on.r, o.off.r, a_on, a_off);
  }
  return img;
}

// A cv::Mat header over the image's bytes (no copy).
cv::Mat as_mat(Image& image) {
  return cv::Mat(static_cast<int>(image.height), static_cast<int>(image.width), CV_8UC3,
                 image.bgr.data());
}
cv::Mat as_mat(const Image& image) {
  return cv::Mat(static_cast<int>(image.height), static_cast<int>(image.width), CV_8UC3,
                 const_cast<uint8_t*>(image.bgr.data()));
}

}  // namespace

Image::Image(uint32_t w, uint32_t h, Colour fill) : width(w), height(h) {
  bgr.resize(static_cast<size_t>(w) * h * 3);
  for (size_t i = 0; i < bgr.size(); i += 3) {
    bgr[i] = fill.b;
    bgr[i + 1] = fill.g;
    bgr[i + 2] = fill.r;
  }
}

Image event_image(const events::Histogram& h, const EventImageOptions& options) {
  const size_t plane = static_cast<size_t>(h.width()) * h.height();
  const float* data = h.data().data();
  return from_counts(h.width(), h.height(), data, data + plane, options);
}

Image event_image(std::span<const events::Event> events, events::Resolution res,
                  const EventImageOptions& options) {
  const size_t plane = static_cast<size_t>(res.width) * res.height;
  std::vector<float> counts(2 * plane, 0.0f);
  for (const events::Event& e : events) {
    if (!res.contains(e)) continue;
    const size_t i = static_cast<size_t>(e.y) * res.width + e.x;
    counts[(e.p ? plane : 0) + i] += 1.0f;
  }
  return from_counts(res.width, res.height, counts.data(), counts.data() + plane, options);
}

Image upscale(const Image& image, int factor) {
  if (factor < 1 || factor > 64) {
    throw std::invalid_argument(fmt::format("upscale factor {} is not in 1..64", factor));
  }
  const auto f = static_cast<uint32_t>(factor);
  Image out(image.width * f, image.height * f);
  for (uint32_t y = 0; y < out.height; ++y) {
    for (uint32_t x = 0; x < out.width; ++x) {
      const size_t src = (static_cast<size_t>(y / f) * image.width + x / f) * 3;
      const size_t dst = (static_cast<size_t>(y) * out.width + x) * 3;
      std::copy_n(image.bgr.data() + src, 3, out.bgr.data() + dst);
    }
  }
  return out;
}

void draw_boxes(Image& image, std::span<const LabeledBox> boxes, float scale) {
  if (image.bgr.empty()) return;
  cv::Mat m = as_mat(image);
  const int thickness = std::max(1, static_cast<int>(scale / 2));
  const double font = 0.3 * std::max(1.0f, scale / 1.5f);
  for (const LabeledBox& b : boxes) {
    const cv::Scalar c(b.colour.b, b.colour.g, b.colour.r);
    const cv::Point p0(static_cast<int>(b.x * scale), static_cast<int>(b.y * scale));
    const cv::Point p1(static_cast<int>((b.x + b.w) * scale), static_cast<int>((b.y + b.h) * scale));
    cv::rectangle(m, p0, p1, c, thickness);
    std::string text = b.label;
    if (b.score >= 0) {
      text = text.empty() ? fmt::format("{:.2f}", b.score) : fmt::format("{} {:.2f}", text, b.score);
    }
    if (text.empty()) continue;
    int baseline = 0;
    const cv::Size size = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, font, 1, &baseline);
    // Above the box when there is room, else inside its top edge.
    const int y = p0.y - 2 >= size.height ? p0.y - 2 : p0.y + size.height + 2;
    cv::putText(m, text, cv::Point(p0.x, y), cv::FONT_HERSHEY_SIMPLEX, font, c, 1, cv::LINE_AA);
  }
}

std::vector<LabeledBox> labeled(std::span<const events::Box> boxes, Colour colour) {
  std::vector<LabeledBox> out;
  out.reserve(boxes.size());
  for (const events::Box& b : boxes) {
    LabeledBox l;
    l.x = b.x;
    l.y = b.y;
    l.w = b.w;
    l.h = b.h;
    l.label = b.class_id == 0 ? std::string("gate") : fmt::format("class {}", b.class_id);
    l.score = b.confidence < 1.0f ? b.confidence : -1.0f;
    l.colour = colour;
    out.push_back(l);
  }
  return out;
}

void write_png(const Image& image, const std::filesystem::path& path) {
  bool ok = false;
  try {
    ok = !image.bgr.empty() && cv::imwrite(path.string(), as_mat(image));
  } catch (const cv::Exception& e) {
    throw std::runtime_error(fmt::format("{}: cannot write PNG: {}", path.string(), e.what()));
  }
  if (!ok) throw std::runtime_error(fmt::format("{}: cannot write PNG", path.string()));
}

struct VideoWriter::Impl {
  cv::VideoWriter writer;
};

VideoWriter::VideoWriter(const std::filesystem::path& path, double fps, uint32_t width,
                         uint32_t height)
    : impl_(std::make_unique<Impl>()), path_(path), width_(width), height_(height) {
  if (!(fps > 0) || width == 0 || height == 0) {
    throw std::invalid_argument(fmt::format("{}: video needs fps > 0 and a size (got {} fps, {}x{})",
                                            path.string(), fps, width, height));
  }
  // FFmpeg's MJPEG encoder first (Debian's OpenCV links libavcodec). OpenCV's built-in one is the
  // fallback: it cuts dense frames short (event frames of 20,000 dots at 480 x 360 decode with
  // "premature end of data segment"), which FFmpeg's does not, at half the size.
  const cv::Size size(static_cast<int>(width), static_cast<int>(height));
  const int fourcc = cv::VideoWriter::fourcc('M', 'J', 'P', 'G');
  bool ok = impl_->writer.open(path.string(), cv::CAP_FFMPEG, fourcc, fps, size);
  if (!ok) {
    ok = impl_->writer.open(path.string(), cv::CAP_OPENCV_MJPEG, fourcc, fps, size);
    if (ok) impl_->writer.set(cv::VIDEOWRITER_PROP_QUALITY, 50);  // smaller frames are cut less
  }
  if (!ok) throw std::runtime_error(fmt::format("{}: cannot open MJPG video for writing", path.string()));
}

VideoWriter::~VideoWriter() { close(); }

void VideoWriter::write(const Image& frame) {
  if (frame.width != width_ || frame.height != height_) {
    throw std::runtime_error(fmt::format("{}: frame {} is {}x{}, the video is {}x{}", path_.string(),
                                         frames_, frame.width, frame.height, width_, height_));
  }
  if (!impl_->writer.isOpened()) {
    throw std::runtime_error(fmt::format("{}: video already closed", path_.string()));
  }
  impl_->writer.write(as_mat(frame));
  ++frames_;
}

void VideoWriter::close() {
  if (impl_ && impl_->writer.isOpened()) impl_->writer.release();
}

}  // namespace evrace::viz
