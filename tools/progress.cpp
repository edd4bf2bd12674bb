// ProgressBar: throttled single-line progress on a terminal.
#include "progress.hpp"

#include <unistd.h>

#include <algorithm>
#include <cmath>

#include <fmt/core.h>

namespace evrace::tools {

namespace {

constexpr auto kRedrawPeriod = std::chrono::milliseconds(100);
constexpr int kBarCells = 24;

std::string amount(double value, ProgressBar::Unit unit) {
  if (unit == ProgressBar::Unit::Bytes) {
    const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB"};
    int u = 0;
    while (value >= 1024.0 && u < 4) {
      value /= 1024.0;
      ++u;
    }
    return u == 0 ? fmt::format("{:.0f} {}", value, units[u]) : fmt::format("{:.1f} {}", value, units[u]);
  }
  if (value >= 1e9) return fmt::format("{:.2f} G", value / 1e9);
  if (value >= 1e6) return fmt::format("{:.2f} M", value / 1e6);
  if (value >= 1e4) return fmt::format("{:.1f} k", value / 1e3);
  return fmt::format("{:.0f}", value);
}

std::string clock_text(double seconds) {
  const auto s = static_cast<long long>(std::llround(std::max(0.0, seconds)));
  if (s >= 3600) return fmt::format("{}:{:02}:{:02}", s / 3600, s / 60 % 60, s % 60);
  return fmt::format("{}:{:02}", s / 60, s % 60);
}

}  // namespace

ProgressBar::ProgressBar(std::string label, uint64_t total, Unit unit, Mode mode, std::FILE* stream,
                         std::string item_name)
    : label_(std::move(label)),
      total_(total),
      unit_(unit),
      stream_(stream),
      item_name_(std::move(item_name)),
      enabled_(mode == Mode::Always || (mode == Mode::Auto && stream && isatty(fileno(stream)))),
      start_(Clock::now()),
      last_draw_(start_ - kRedrawPeriod) {}

ProgressBar::~ProgressBar() { finish(); }

void ProgressBar::update(uint64_t done) {
  done_ = done;
  if (!enabled_ || finished_) return;
  const auto now = Clock::now();
  if (now - last_draw_ < kRedrawPeriod) return;
  last_draw_ = now;
  draw();
}

void ProgressBar::finish() {
  if (finished_) return;
  finished_ = true;
  if (!enabled_) return;
  draw();
  std::fputc('\n', stream_);
  std::fflush(stream_);
}

void ProgressBar::draw() {
  const double elapsed = std::chrono::duration<double>(Clock::now() - start_).count();
  std::string line = render(label_, done_, total_, unit_, item_name_, elapsed);
  // Blank out what a longer previous line left behind.
  const size_t width = line.size();
  if (width < last_width_) line.append(last_width_ - width, ' ');
  last_width_ = width;
  fmt::print(stream_, "\r{}", line);
  std::fflush(stream_);
}

std::string ProgressBar::render(const std::string& label, uint64_t done, uint64_t total, Unit unit,
                                const std::string& item_name, double elapsed_s) {
  const double rate = elapsed_s > 0 ? static_cast<double>(done) / elapsed_s : 0.0;
  const std::string suffix = unit == Unit::Items ? " " + item_name : "";
  std::string line = label;
  if (total > 0) {
    const double fraction = std::min(1.0, static_cast<double>(done) / static_cast<double>(total));
    const int cells = static_cast<int>(fraction * kBarCells);
    line += fmt::format(" [{}{}] {:3.0f}% {} / {}{}", std::string(static_cast<size_t>(cells), '#'),
                        std::string(static_cast<size_t>(kBarCells - cells), '.'), fraction * 100.0,
                        amount(static_cast<double>(done), unit), amount(static_cast<double>(total), unit), suffix);
  } else {
    line += fmt::format(" {}{}", amount(static_cast<double>(done), unit), suffix);
  }
  line += fmt::format(" {}{}/s", amount(rate, unit), unit == Unit::Items ? " " + item_name : "");
  if (total > 0 && done < total && rate > 0) {
    line += " ETA " + clock_text(static_cast<double>(total - done) / rate);
  } else {
    line += " " + clock_text(elapsed_s);
  }
  return line;
}

ProgressBar::Mode progress_mode(bool force, bool never) {
  if (never) return ProgressBar::Mode::Never;
  if (force) return ProgressBar::Mode::Always;
  return ProgressBar::Mode::Auto;
}

}  // namespace evrace::tools
