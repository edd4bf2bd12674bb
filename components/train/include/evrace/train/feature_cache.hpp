#pragma once
// The frozen backbone's output of every window of a data set, computed once and kept in memory.
// With --freeze-backbone the recurrent stages train only the GRU and the head, so the backbone is
// a fixed function of the window: it runs in eval mode (batch norm on its running statistics, as
// at inference) over each window once, and every later visit of that window (every epoch) reads
// the stored features instead of running the sparse VGG forward and backward again.
//
// The windows run in fixed chunks of 16 consecutive windows of one recording, the same chunks at
// every run, so a resumed run reads the same bits as an uninterrupted one (a window's features
// in a chunk equal its features alone up to float rounding: GEMM blocking depends on the batch).
// At the paper's sizes a window's features are at most 5 x 7 sites x 256 floats (36 KB with its
// sites).

#include <cstdint>
#include <functional>
#include <vector>

#include "evrace/nn/models.hpp"
#include "evrace/nn/thread_pool.hpp"
#include "evrace/train/dataset.hpp"
#include "evrace/train/recording_windows.hpp"

namespace evrace::train {

class FeatureCache {
 public:
  // Runs model.backbone() in eval mode over every full window of every recording, `pool` threads
  // inside each chunk. progress(done, total) is called after each chunk (may be empty).
  // Errors of the readers name the file (RecordingWindowReader). Before any work, the largest
  // size the features can take (every grid site active) is checked against `limit_bytes`
  // (0: the memory the system reports available); std::runtime_error if it does not fit.
  static FeatureCache build(nn::WindowNetwork& model, const std::vector<Recording>& recordings,
                            const WindowOptions& options, nn::ThreadPool* pool,
                            const std::function<void(uint64_t, uint64_t)>& progress, uint64_t limit_bytes = 0);

  // One window per lane: recordings[l], window windows[l] -> sparse features, batch index = lane.
  // Throws std::out_of_range naming the recording and window if one was not cached.
  nn::Tensor gather(const std::vector<size_t>& recordings, const std::vector<uint64_t>& windows) const;

  uint64_t windows() const;
  uint64_t bytes() const;  // feature values and sites held

 private:
  struct Window {
    std::vector<nn::Site> sites;  // batch 0
    std::vector<float> values;    // [sites x channels] row-major
  };
  std::vector<std::vector<Window>> windows_;  // [recording][window]
  int32_t rows_ = 0;
  int32_t cols_ = 0;
  int32_t channels_ = 0;
};

}  // namespace evrace::train
