#pragma once
// A fixed set of worker threads that runs numbered tasks. Kernels split their work into tasks
// whose boundaries do not depend on the thread count and whose outputs do not overlap, so the
// results are bit-identical for any number of threads (no atomics on floats, no reduction whose
// order depends on scheduling).

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace evrace::nn {

class ThreadPool {
 public:
  // threads >= 1 (the calling thread is one of them); throws std::invalid_argument otherwise.
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int threads() const { return static_cast<int>(workers_.size()) + 1; }

  // Runs task(0) .. task(n_tasks - 1), in any order and on any thread, and returns when all are
  // done; the first exception thrown by a task is rethrown here. Not reentrant: a task must not
  // call run() on the same pool.
  void run(int n_tasks, const std::function<void(int)>& task);

 private:
  void worker_loop();
  void take_tasks();

  std::vector<std::thread> workers_;
  std::mutex run_mutex_;  // one run() at a time
  std::mutex mutex_;
  std::condition_variable wake_;
  std::condition_variable finished_;
  const std::function<void(int)>* task_ = nullptr;
  int n_tasks_ = 0;
  std::atomic<int> next_task_{0};
  size_t busy_workers_ = 0;
  uint64_t generation_ = 0;
  bool stopping_ = false;
  std::exception_ptr error_;
};

// Runs on the pool, or serially in task order when pool is null.
void parallel_for(ThreadPool* pool, int n_tasks, const std::function<void(int)>& task);

// Number of fixed-size chunks covering [0, n).
inline int chunk_count(int64_t n, int64_t chunk) { return static_cast<int>((n + chunk - 1) / chunk); }

}  // namespace evrace::nn
