#pragma once
// Pictures of `evrace demo`: one window as an event image with its detections (green, with
// score) and the simulator's truth (grey), a contact sheet of several, and the terminal picture
// of a window with the largest detection outlined.

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "evrace/detector/window_inference.hpp"
#include "evrace/events/boxes.hpp"
#include "evrace/events/event.hpp"
#include "evrace/viz/event_image.hpp"

namespace evrace::tools::demo {

// The largest box by area (what a race planner would steer to); nullopt when there is none.
std::optional<detector::SensorDetection> largest_detection(std::span<const detector::SensorDetection> detections);

// Event image enlarged by `scale` (1..64), truth boxes grey, then detections green on top.
viz::Image draw_window(std::span<const events::Event> events, events::Resolution resolution,
                       std::span<const detector::SensorDetection> detections,
                       std::span<const events::Box> truth, int scale);

// Tiles (all the size of the first) in rows of `columns`, separated by a 4 px grey border.
// Throws std::invalid_argument for no tile, a tile of another size or columns < 1.
viz::Image contact_sheet(const std::vector<viz::Image>& tiles, int columns);

// driver::render_ascii of the events with `box` outlined in 'o' (same cell mapping).
std::string ascii_window(const std::vector<events::Event>& events, events::Resolution resolution,
                         const std::optional<detector::SensorDetection>& box, int columns, int rows);

}  // namespace evrace::tools::demo
