// Line plots with OpenCV drawing primitives (evrace/viz/plot.hpp).
#include "evrace/viz/plot.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <fmt/core.h>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace evrace::viz {

namespace {

// A colour-blind-friendly palette (Okabe-Ito), BGR.
const cv::Scalar kPalette[] = {{178, 114, 0}, {0, 94, 213}, {115, 158, 0}, {167, 121, 204},
                               {233, 180, 86}, {66, 228, 240}, {0, 159, 230}, {0, 0, 0}};
constexpr int kFont = cv::FONT_HERSHEY_SIMPLEX;
constexpr double kFontScale = 0.45;

struct Range {
  double lo = 0.0;
  double hi = 1.0;
};

void validate(const std::vector<Series>& series, const PlotOptions& options) {
  if (options.width < 200 || options.height < 150) {
    throw std::invalid_argument(fmt::format("plot: size {} x {} is too small (at least 200 x 150)",
                                            options.width, options.height));
  }
  for (const Series& s : series) {
    if (s.x.size() != s.y.size()) {
      throw std::invalid_argument(fmt::format("plot: series '{}' has {} x values but {} y values", s.name,
                                              s.x.size(), s.y.size()));
    }
  }
}

double y_value(double y, bool log_y) {
  if (!log_y) return y;
  return y > 0.0 ? std::log10(y) : std::numeric_limits<double>::quiet_NaN();
}

// Data range of the finite points, widened when empty or flat.
Range data_range(const std::vector<Series>& series, bool use_x, bool log_y) {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -lo;
  for (const Series& s : series) {
    for (size_t i = 0; i < s.x.size(); ++i) {
      const double y = y_value(s.y[i], log_y);
      if (!std::isfinite(s.x[i]) || !std::isfinite(y)) continue;
      const double v = use_x ? s.x[i] : y;
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  if (!std::isfinite(lo)) return {0.0, 1.0};
  if (hi <= lo) {
    const double pad = lo == 0.0 ? 1.0 : std::abs(lo) * 0.1;
    return {lo - pad, hi + pad};
  }
  return {lo, hi};
}

}  // namespace

std::vector<double> nice_ticks(double lo, double hi, int32_t target) {
  if (!(lo < hi) || !std::isfinite(lo) || !std::isfinite(hi)) {
    throw std::invalid_argument(fmt::format("nice_ticks: bad range [{}, {}]", lo, hi));
  }
  const double raw = (hi - lo) / std::max(1, target);
  const double magnitude = std::pow(10.0, std::floor(std::log10(raw)));
  double step = magnitude;
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    step = m * magnitude;
    if (step >= raw) break;
  }
  std::vector<double> ticks;
  const double first = std::ceil(lo / step - 1e-9) * step;
  for (double t = first; t <= hi + step * 1e-9; t += step) {
    ticks.push_back(std::abs(t) < step * 1e-9 ? 0.0 : t);
  }
  return ticks;
}

std::string tick_label(double value, double step) {
  if (std::abs(value) >= 1e5 || (value != 0.0 && std::abs(value) < 1e-4)) return fmt::format("{:.3g}", value);
  const int decimals = step >= 1.0 ? 0 : static_cast<int>(std::ceil(-std::log10(step) - 1e-9));
  return fmt::format("{:.{}f}", value, decimals);
}

std::vector<uint8_t> render_line_plot(const std::vector<Series>& series, const PlotOptions& options) {
  validate(series, options);
  const int w = options.width;
  const int h = options.height;
  cv::Mat image(h, w, CV_8UC3, cv::Scalar(255, 255, 255));

  // Plot area inside margins for tick labels, axis titles and the title.
  const int left = 70, right = w - 20, top = options.title.empty() ? 20 : 40, bottom = h - 50;

  Range xr = data_range(series, true, false);
  Range yr = data_range(series, false, options.log_y);
  if (!options.log_y) {
    const double pad = (yr.hi - yr.lo) * 0.05;
    yr = {yr.lo - pad, yr.hi + pad};
  }
  if (options.x_min) xr.lo = *options.x_min;
  if (options.x_max) xr.hi = *options.x_max;
  if (options.y_min) yr.lo = y_value(*options.y_min, options.log_y);
  if (options.y_max) yr.hi = y_value(*options.y_max, options.log_y);
  if (!(xr.lo < xr.hi) || !(yr.lo < yr.hi)) {
    throw std::invalid_argument(fmt::format("plot '{}': empty axis range x [{}, {}], y [{}, {}]", options.title,
                                            xr.lo, xr.hi, yr.lo, yr.hi));
  }
  auto px = [&](double x) { return left + (x - xr.lo) / (xr.hi - xr.lo) * (right - left); };
  auto py = [&](double y) { return bottom - (y - yr.lo) / (yr.hi - yr.lo) * (bottom - top); };
  const cv::Scalar black(0, 0, 0), grid(225, 225, 225), grey(90, 90, 90);

  // Grid lines and tick labels.
  const std::vector<double> xt = nice_ticks(xr.lo, xr.hi, 8);
  const std::vector<double> yt = nice_ticks(yr.lo, yr.hi, 6);
  const double xstep = xt.size() > 1 ? xt[1] - xt[0] : 1.0;
  const double ystep = yt.size() > 1 ? yt[1] - yt[0] : 1.0;
  for (const double t : xt) {
    const int x = static_cast<int>(std::lround(px(t)));
    cv::line(image, {x, top}, {x, bottom}, grid, 1);
    cv::line(image, {x, bottom}, {x, bottom + 5}, black, 1);
    const std::string text = tick_label(t, xstep);
    int base = 0;
    const cv::Size size = cv::getTextSize(text, kFont, kFontScale, 1, &base);
    cv::putText(image, text, {x - size.width / 2, bottom + 8 + size.height}, kFont, kFontScale, grey, 1, cv::LINE_AA);
  }
  for (const double t : yt) {
    const int y = static_cast<int>(std::lround(py(t)));
    cv::line(image, {left, y}, {right, y}, grid, 1);
    cv::line(image, {left - 5, y}, {left, y}, black, 1);
    const std::string text = options.log_y ? fmt::format("1e{}", tick_label(t, ystep)) : tick_label(t, ystep);
    int base = 0;
    const cv::Size size = cv::getTextSize(text, kFont, kFontScale, 1, &base);
    cv::putText(image, text, {left - 8 - size.width, y + size.height / 2}, kFont, kFontScale, grey, 1, cv::LINE_AA);
  }
  cv::rectangle(image, {left, top}, {right, bottom}, black, 1);

  // Curves, clipped to the plot area.
  cv::Mat area = image(cv::Rect(left, top, right - left + 1, bottom - top + 1));
  for (size_t s = 0; s < series.size(); ++s) {
    const cv::Scalar colour = kPalette[s % std::size(kPalette)];
    std::vector<cv::Point> run;
    auto flush = [&] {
      if (run.size() == 1) cv::circle(area, run[0], 2, colour, cv::FILLED, cv::LINE_AA);
      if (run.size() > 1) cv::polylines(area, run, false, colour, 2, cv::LINE_AA);
      run.clear();
    };
    for (size_t i = 0; i < series[s].x.size(); ++i) {
      const double y = y_value(series[s].y[i], options.log_y);
      if (!std::isfinite(series[s].x[i]) || !std::isfinite(y)) {
        flush();
        continue;
      }
      run.emplace_back(static_cast<int>(std::lround(px(series[s].x[i]))) - left,
                       static_cast<int>(std::lround(py(y))) - top);
    }
    flush();
  }

  // Title and axis titles.
  auto centred = [&](const std::string& text, int cx, int baseline, double scale) {
    int base = 0;
    const cv::Size size = cv::getTextSize(text, kFont, scale, 1, &base);
    cv::putText(image, text, {cx - size.width / 2, baseline}, kFont, scale, black, 1, cv::LINE_AA);
  };
  if (!options.title.empty()) centred(options.title, (left + right) / 2, 26, 0.6);
  if (!options.x_label.empty()) centred(options.x_label, (left + right) / 2, h - 12, 0.5);
  if (!options.y_label.empty()) {
    // Vertical text: draw horizontally on a strip, then rotate it into the left margin.
    int base = 0;
    const cv::Size size = cv::getTextSize(options.y_label, kFont, 0.5, 1, &base);
    cv::Mat strip(size.height + base + 4, size.width + 4, CV_8UC3, cv::Scalar(255, 255, 255));
    cv::putText(strip, options.y_label, {2, size.height + 2}, kFont, 0.5, black, 1, cv::LINE_AA);
    cv::Mat rotated;
    cv::rotate(strip, rotated, cv::ROTATE_90_COUNTERCLOCKWISE);
    const int y0 = std::max(0, (top + bottom) / 2 - rotated.rows / 2);
    const int rows = std::min(rotated.rows, h - y0);
    if (rotated.cols + 4 < left - 30 && rows > 0) rotated(cv::Rect(0, 0, rotated.cols, rows)).copyTo(image(cv::Rect(4, y0, rotated.cols, rows)));
  }

  // Legend in the top-right corner of the plot area.
  if (!series.empty()) {
    int legend_w = 0;
    for (const Series& s : series) {
      int base = 0;
      legend_w = std::max(legend_w, cv::getTextSize(s.name, kFont, kFontScale, 1, &base).width);
    }
    legend_w += 40;
    const int line_h = 18;
    const int x0 = std::max(left + 2, right - legend_w - 8);
    const int y0 = top + 8;
    cv::rectangle(image, {x0, y0}, {right - 8, y0 + line_h * static_cast<int>(series.size()) + 6},
                  cv::Scalar(255, 255, 255), cv::FILLED);
    cv::rectangle(image, {x0, y0}, {right - 8, y0 + line_h * static_cast<int>(series.size()) + 6}, grey, 1);
    for (size_t s = 0; s < series.size(); ++s) {
      const int y = y0 + 4 + line_h * static_cast<int>(s) + line_h / 2;
      cv::line(image, {x0 + 6, y}, {x0 + 28, y}, kPalette[s % std::size(kPalette)], 2, cv::LINE_AA);
      cv::putText(image, series[s].name, {x0 + 34, y + 5}, kFont, kFontScale, black, 1, cv::LINE_AA);
    }
  }

  std::vector<uint8_t> pixels(static_cast<size_t>(w) * static_cast<size_t>(h) * 3);
  for (int r = 0; r < h; ++r) std::copy_n(image.ptr<uint8_t>(r), w * 3, pixels.data() + static_cast<size_t>(r) * w * 3);
  return pixels;
}

void write_line_plot(const std::filesystem::path& path, const std::vector<Series>& series,
                     const PlotOptions& options) {
  std::vector<uint8_t> pixels = render_line_plot(series, options);
  const cv::Mat image(options.height, options.width, CV_8UC3, pixels.data());
  bool ok = false;
  try {
    ok = cv::imwrite(path.string(), image);
  } catch (const cv::Exception& e) {
    throw std::runtime_error(fmt::format("plot: cannot write {}: {}", path.string(), e.what()));
  }
  if (!ok) throw std::runtime_error(fmt::format("plot: cannot write {}", path.string()));
}

}  // namespace evrace::viz
