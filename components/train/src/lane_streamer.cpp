#include "evrace/train/lane_streamer.hpp"

#include <numeric>
#include <stdexcept>

#include <fmt/core.h>

#include "evrace/nn/random.hpp"

namespace evrace::train {

LaneStreamer::LaneStreamer(std::vector<Recording> recordings, int32_t lanes, uint64_t seed,
                           const WindowOptions& options)
    : recordings_(std::move(recordings)), lanes_(lanes), seed_(seed), options_(options) {
  if (lanes < 1) throw std::invalid_argument(fmt::format("lanes must be at least 1 (got {})", lanes));
  for (const Recording& r : recordings_) {
    window_counts_.push_back(count_windows(r, options_.window_events));
    total_windows_ += window_counts_.back();
  }
  if (total_windows_ == 0) {
    throw std::invalid_argument(fmt::format("data set of {} recordings has no full window of {} events",
                                            recordings_.size(), options_.window_events));
  }
  lane_state_.resize(static_cast<size_t>(lanes_));
  for (int32_t l = 0; l < lanes_; ++l) open(l);
}

size_t LaneStreamer::recording_at(uint64_t g) {
  const uint64_t n = recordings_.size();
  const uint64_t epoch = g / n;
  auto it = permutations_.find(epoch);
  if (it == permutations_.end()) {
    // Fisher-Yates from a generator seeded by (seed, epoch): the same on every platform.
    std::vector<size_t> p(n);
    std::iota(p.begin(), p.end(), size_t{0});
    nn::Random rng(seed_ * 0x9E3779B97F4A7C15ULL + epoch + 1);
    for (size_t i = n; i > 1; --i) {
      const size_t j = static_cast<size_t>(rng.uniform() * static_cast<double>(i));
      std::swap(p[i - 1], p[std::min(j, i - 1)]);
    }
    it = permutations_.emplace(epoch, std::move(p)).first;
    // Keep the cache small: lanes are never more than a few epochs apart.
    while (permutations_.size() > 8) permutations_.erase(permutations_.begin());
  }
  return it->second[g % n];
}

void LaneStreamer::open(int32_t l) {
  Lane& lane = lane_state_[static_cast<size_t>(l)];
  // Skip recordings without a full window (they would never produce one).
  for (int guard = 0;; ++guard) {
    const uint64_t g = static_cast<uint64_t>(l) + lane.position.sequence * static_cast<uint64_t>(lanes_);
    lane.recording = recording_at(g);
    if (window_counts_[lane.recording] > 0) break;
    ++lane.position.sequence;
    lane.position.window = 0;
    if (guard > static_cast<int>(recordings_.size()) * 4 + 16) {
      throw std::logic_error("lane streamer: no recording with a full window found");
    }
  }
  lane.reader = std::make_unique<RecordingWindowReader>(recordings_[lane.recording], options_);
  if (lane.position.window > 0 && !lane.reader->skip(lane.position.window)) {
    throw std::runtime_error(fmt::format("resume: {} has fewer than {} windows", recordings_[lane.recording].events.string(),
                                         lane.position.window));
  }
}

void LaneStreamer::next(LaneBatch& out) {
  out.windows.resize(static_cast<size_t>(lanes_));
  out.starts.assign(static_cast<size_t>(lanes_), false);
  out.recordings.assign(static_cast<size_t>(lanes_), 0);
  out.mappings.assign(static_cast<size_t>(lanes_), nullptr);
  for (int32_t l = 0; l < lanes_; ++l) {
    Lane& lane = lane_state_[static_cast<size_t>(l)];
    LabeledWindow& w = out.windows[static_cast<size_t>(l)];
    // A recording may hold fewer windows than counted (dropped events): move on until one comes.
    int tries = 0;
    while (!lane.reader->next(w)) {
      ++lane.position.sequence;
      lane.position.window = 0;
      open(l);
      if (++tries > static_cast<int>(recordings_.size()) * 2 + 4) {
        throw std::runtime_error("lane streamer: recordings yield no windows");
      }
    }
    out.starts[static_cast<size_t>(l)] = lane.position.window == 0;
    out.recordings[static_cast<size_t>(l)] = lane.recording;
    out.mappings[static_cast<size_t>(l)] = &lane.reader->mapping();
    ++lane.position.window;
  }
}

std::vector<LanePosition> LaneStreamer::positions() const {
  std::vector<LanePosition> p;
  for (const Lane& lane : lane_state_) p.push_back(lane.position);
  return p;
}

void LaneStreamer::restore(const std::vector<LanePosition>& positions) {
  if (positions.size() != static_cast<size_t>(lanes_)) {
    throw std::invalid_argument(fmt::format("resume: {} lane positions for {} lanes", positions.size(), lanes_));
  }
  for (int32_t l = 0; l < lanes_; ++l) {
    lane_state_[static_cast<size_t>(l)].position = positions[static_cast<size_t>(l)];
    open(l);
  }
}

}  // namespace evrace::train
