#pragma once
// Training batches from parallel lanes (SPEC.md section 5): L lanes each play recordings back to
// back; every step stacks one window per lane. The recordings form an endless sequence
// G = P_0 ++ P_1 ++ ... where P_k is epoch k's permutation of the data set drawn from the seed;
// lane l plays G[l], G[l + L], G[l + 2L], ... so lanes hold different recordings whenever there
// are at least L of them. A lane's first window of a recording is flagged so the caller resets
// that lane's recurrent state. Positions can be saved and restored for exact resume.

#include <cstdint>
#include <map>
#include <memory>
#include <vector>

#include "evrace/train/recording_windows.hpp"

namespace evrace::train {

struct LanePosition {
  uint64_t sequence = 0;  // j: the lane plays G[lane + j * lanes]
  uint64_t window = 0;    // windows already taken from that recording
};

struct LaneBatch {
  std::vector<LabeledWindow> windows;  // one per lane
  std::vector<bool> starts;            // lane's window is the first of its recording
  std::vector<size_t> recordings;      // index into the data set, per lane
  // Each lane's plane mapping; valid until the next call to next() or restore().
  std::vector<const events::PlaneMapping*> mappings;
};

class LaneStreamer {
 public:
  // Throws std::invalid_argument for lanes < 1 or a data set without a single full window
  // (window counts are read once, here).
  LaneStreamer(std::vector<Recording> recordings, int32_t lanes, uint64_t seed, const WindowOptions& options);

  void next(LaneBatch& out);

  int32_t lanes() const { return lanes_; }
  uint64_t total_windows() const { return total_windows_; }  // one epoch
  const std::vector<Recording>& recordings() const { return recordings_; }
  // Data-set index of G[g].
  size_t recording_at(uint64_t g);

  std::vector<LanePosition> positions() const;
  // Reopens each lane's recording and skips to its window (throws std::invalid_argument on a
  // lane count mismatch).
  void restore(const std::vector<LanePosition>& positions);

 private:
  struct Lane {
    LanePosition position;
    std::unique_ptr<RecordingWindowReader> reader;
    size_t recording = 0;
  };
  void open(int32_t lane);

  std::vector<Recording> recordings_;
  std::vector<uint64_t> window_counts_;
  int32_t lanes_;
  uint64_t seed_;
  WindowOptions options_;
  uint64_t total_windows_ = 0;
  std::vector<Lane> lane_state_;
  std::map<uint64_t, std::vector<size_t>> permutations_;  // by epoch, drawn on demand
};

}  // namespace evrace::train
