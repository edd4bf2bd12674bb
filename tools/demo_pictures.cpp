#include "demo_pictures.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include <fmt/core.h>

#include "evrace/driver/packet_monitor.hpp"

namespace evrace::tools::demo {

std::optional<detector::SensorDetection> largest_detection(std::span<const detector::SensorDetection> detections) {
  std::optional<detector::SensorDetection> best;
  for (const detector::SensorDetection& d : detections) {
    if (!best || d.w * d.h > best->w * best->h) best = d;
  }
  return best;
}

viz::Image draw_window(std::span<const events::Event> events, events::Resolution resolution,
                       std::span<const detector::SensorDetection> detections,
                       std::span<const events::Box> truth, int scale) {
  viz::Image image = viz::upscale(viz::event_image(events, resolution), scale);
  std::vector<viz::LabeledBox> boxes;
  for (const events::Box& b : truth) {
    boxes.push_back({b.x, b.y, b.w, b.h, "truth", -1, viz::Colour{150, 150, 150}});
  }
  for (const detector::SensorDetection& d : detections) {
    boxes.push_back({d.x, d.y, d.w, d.h, "gate", d.score, viz::Colour{0, 160, 0}});
  }
  viz::draw_boxes(image, boxes, static_cast<float>(scale));
  return image;
}

viz::Image contact_sheet(const std::vector<viz::Image>& tiles, int columns) {
  if (tiles.empty() || columns < 1) {
    throw std::invalid_argument(fmt::format("contact sheet: {} tiles in {} columns", tiles.size(), columns));
  }
  constexpr uint32_t kBorder = 4;
  const uint32_t w = tiles.front().width, h = tiles.front().height;
  const auto cols = static_cast<uint32_t>(std::min<size_t>(tiles.size(), static_cast<size_t>(columns)));
  const auto rows = static_cast<uint32_t>((tiles.size() + cols - 1) / cols);
  viz::Image sheet(cols * w + (cols + 1) * kBorder, rows * h + (rows + 1) * kBorder, viz::Colour{90, 90, 90});
  for (size_t i = 0; i < tiles.size(); ++i) {
    const viz::Image& t = tiles[i];
    if (t.width != w || t.height != h) {
      throw std::invalid_argument(fmt::format("contact sheet: tile {} is {}x{}, not {}x{}", i, t.width, t.height, w, h));
    }
    const uint32_t x0 = kBorder + static_cast<uint32_t>(i % cols) * (w + kBorder);
    const uint32_t y0 = kBorder + static_cast<uint32_t>(i / cols) * (h + kBorder);
    for (uint32_t y = 0; y < h; ++y) {
      std::memcpy(&sheet.bgr[(static_cast<size_t>(y0 + y) * sheet.width + x0) * 3],
                  &t.bgr[static_cast<size_t>(y) * w * 3], static_cast<size_t>(w) * 3);
    }
  }
  return sheet;
}

std::string ascii_window(const std::vector<events::Event>& events, events::Resolution resolution,
                         const std::optional<detector::SensorDetection>& box, int columns, int rows) {
  std::string text = driver::render_ascii(events, resolution, columns, rows);
  if (!box || text.empty()) return text;
  // render_ascii's rows: "    |" + columns cells + "|\n"; cell (c, r) covers x in
  // [c W / columns, (c + 1) W / columns).
  const size_t row_len = 5 + static_cast<size_t>(columns) + 2;
  auto cell = [](float v, uint32_t size, int cells) {
    const int c = static_cast<int>(std::floor(static_cast<double>(v) * cells / size));
    return std::clamp(c, 0, cells - 1);
  };
  const int c0 = cell(box->x, resolution.width, columns);
  const int c1 = cell(box->x + box->w - 1e-3f, resolution.width, columns);
  const int r0 = cell(box->y, resolution.height, rows);
  const int r1 = cell(box->y + box->h - 1e-3f, resolution.height, rows);
  for (int r = r0; r <= r1; ++r) {
    for (int c = c0; c <= c1; ++c) {
      if (r != r0 && r != r1 && c != c0 && c != c1) continue;
      text[static_cast<size_t>(r) * row_len + 5 + static_cast<size_t>(c)] = 'o';
    }
  }
  return text;
}

}  // namespace evrace::tools::demo
