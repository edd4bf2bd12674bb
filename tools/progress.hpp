#pragma once
// A one-line progress bar on stderr for long `evrace` jobs (scanning, converting, recording).
// Shown only when the stream is a terminal, unless forced; redraws at most ~10 times a second;
// finish() (or the destructor) draws the final state and ends the line.

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

namespace evrace::tools {

class ProgressBar {
 public:
  enum class Unit { Bytes, Items };
  enum class Mode { Auto, Always, Never };  // Auto: only when the stream is a TTY

  // total 0 = unknown (no percentage, no ETA). item_name labels Items ("events", "packets").
  ProgressBar(std::string label, uint64_t total, Unit unit = Unit::Bytes, Mode mode = Mode::Auto,
              std::FILE* stream = stderr, std::string item_name = "items");
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

  void update(uint64_t done);  // absolute progress
  void add(uint64_t delta) { update(done_ + delta); }
  void finish();               // idempotent
  bool enabled() const { return enabled_; }

  // The text of one bar line (no '\r'); public for tests.
  static std::string render(const std::string& label, uint64_t done, uint64_t total, Unit unit,
                            const std::string& item_name, double elapsed_s);

 private:
  using Clock = std::chrono::steady_clock;
  void draw();

  std::string label_;
  uint64_t total_;
  Unit unit_;
  std::FILE* stream_;
  std::string item_name_;
  bool enabled_;
  bool finished_ = false;
  uint64_t done_ = 0;
  size_t last_width_ = 0;
  Clock::time_point start_;
  Clock::time_point last_draw_;
};

// Parses a --progress / --no-progress pair into a mode.
ProgressBar::Mode progress_mode(bool force, bool never);

}  // namespace evrace::tools
