#pragma once
// Line plots as PNG (loss curves, precision/recall curves): axes with "nice" ticks and their
// labels, axis titles, a title and a legend, drawn with OpenCV (kept private to evrace_viz).

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace evrace::viz {

struct Series {
  std::string name;       // legend text
  std::vector<double> x;  // same length as y; non-finite points are skipped (gaps)
  std::vector<double> y;
};

struct PlotOptions {
  std::string title;
  std::string x_label;
  std::string y_label;
  int32_t width = 800;   // pixels, >= 200
  int32_t height = 500;  // pixels, >= 150
  // Axis ranges; unset = from the data (with a small margin on y).
  std::optional<double> x_min, x_max, y_min, y_max;
  bool log_y = false;  // log10 y axis (non-positive values are skipped)
};

// Tick positions covering [lo, hi] with steps of 1, 2 or 5 x 10^k, about `target` of them.
// lo < hi required (std::invalid_argument otherwise).
std::vector<double> nice_ticks(double lo, double hi, int32_t target = 6);

// A tick's label: as few digits as the step needs ("0.25", "1e+04" for large values).
std::string tick_label(double value, double step);

// Renders the plot as an 8-bit BGR image, row-major, 3 bytes per pixel (width*height*3 bytes).
std::vector<uint8_t> render_line_plot(const std::vector<Series>& series, const PlotOptions& options);

// Writes the plot as PNG. Throws std::invalid_argument on bad options or a series whose x and
// y lengths differ (naming the series), std::runtime_error naming the path if it cannot be written.
void write_line_plot(const std::filesystem::path& path, const std::vector<Series>& series,
                     const PlotOptions& options);

}  // namespace evrace::viz
