#include "evrace/detector/latest_window_queue.hpp"

namespace evrace::detector {

void LatestWindowQueue::put(WindowJob job) {
  {
    std::unique_lock lock(mutex_);
    if (lossless_) taken_.wait(lock, [this] { return !pending_.has_value() || closed_; });
    if (closed_) return;
    ++puts_;
    if (pending_) {
      ++dropped_;
      // A reset the dropped window carried must not be lost, and the drop itself breaks the
      // sequence when configured so.
      if (reset_on_drop_ || pending_->reset_before) job.reset_before = true;
    }
    pending_ = std::move(job);
  }
  ready_.notify_one();
}

std::optional<WindowJob> LatestWindowQueue::take(std::chrono::nanoseconds timeout) {
  std::unique_lock lock(mutex_);
  ready_.wait_for(lock, timeout, [this] { return pending_.has_value() || closed_; });
  if (closed_ || !pending_) return std::nullopt;
  std::optional<WindowJob> out = std::move(pending_);
  pending_.reset();
  lock.unlock();
  taken_.notify_all();
  return out;
}

void LatestWindowQueue::close() {
  {
    std::lock_guard lock(mutex_);
    closed_ = true;
  }
  ready_.notify_all();
  taken_.notify_all();
}

uint64_t LatestWindowQueue::dropped() const {
  std::lock_guard lock(mutex_);
  return dropped_;
}

uint64_t LatestWindowQueue::put_count() const {
  std::lock_guard lock(mutex_);
  return puts_;
}

}  // namespace evrace::detector
