// Workers sleep on a condition variable between runs; tasks are handed out by an atomic counter
// (which thread runs a task does not affect its result).

#include "evrace/nn/thread_pool.hpp"

#include <stdexcept>
#include <string>

namespace evrace::nn {

ThreadPool::ThreadPool(int threads) {
  if (threads < 1) {
    throw std::invalid_argument("thread pool: thread count must be at least 1, got " +
                                std::to_string(threads));
  }
  for (int i = 1; i < threads; ++i) {
    workers_.emplace_back([this] { worker_loop(); });
  }
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  for (std::thread& t : workers_) {
    t.join();
  }
}

void ThreadPool::take_tasks() {
  for (;;) {
    const int t = next_task_.fetch_add(1);
    if (t >= n_tasks_) {
      return;
    }
    try {
      (*task_)(t);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!error_) {
        error_ = std::current_exception();
      }
    }
  }
}

void ThreadPool::worker_loop() {
  uint64_t seen = 0;
  for (;;) {
    std::unique_lock<std::mutex> lock(mutex_);
    wake_.wait(lock, [&] { return stopping_ || generation_ != seen; });
    if (stopping_) {
      return;
    }
    seen = generation_;
    lock.unlock();
    take_tasks();
    lock.lock();
    if (--busy_workers_ == 0) {
      finished_.notify_one();
    }
  }
}

void ThreadPool::run(int n_tasks, const std::function<void(int)>& task) {
  if (n_tasks <= 0) {
    return;
  }
  if (workers_.empty() || n_tasks == 1) {
    for (int t = 0; t < n_tasks; ++t) {
      task(t);
    }
    return;
  }
  std::lock_guard<std::mutex> one_run(run_mutex_);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    task_ = &task;
    n_tasks_ = n_tasks;
    next_task_.store(0);
    busy_workers_ = workers_.size();
    error_ = nullptr;
    ++generation_;
  }
  wake_.notify_all();
  take_tasks();
  std::exception_ptr error;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    finished_.wait(lock, [&] { return busy_workers_ == 0; });
    task_ = nullptr;
    error = error_;
  }
  if (error) {
    std::rethrow_exception(error);
  }
}

void parallel_for(ThreadPool* pool, int n_tasks, const std::function<void(int)>& task) {
  if (pool == nullptr) {
    for (int t = 0; t < n_tasks; ++t) {
      task(t);
    }
    return;
  }
  pool->run(n_tasks, task);
}

}  // namespace evrace::nn
