#pragma once
/// \file thread_pool.hpp
/// ThreadPool: a few persistent std::threads that run one task on every thread and wait for it.

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

namespace springs::detail {

/// `threads - 1` workers plus the calling thread. run(fn) calls fn(t) once for every t in
/// [0, size()) (t = 0 on the caller) and returns when all calls have returned. A dispatch
/// allocates nothing: the task is passed as a function pointer and a context pointer. Idle
/// workers spin briefly (so back-to-back steps do not pay a wake-up) and then sleep on a
/// condition variable, so an idle pool costs no CPU. Not copyable; one run() at a time.
class ThreadPool {
 public:
  explicit ThreadPool(int threads) {
    const int n = threads > 1 ? threads : 1;
    workers_.reserve(static_cast<std::size_t>(n - 1));
    for (int t = 1; t < n; ++t) workers_.emplace_back([this, t] { work(t); });
  }
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;
  ~ThreadPool() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
      generation_.fetch_add(1, std::memory_order_release);
    }
    start_.notify_all();
    for (auto& w : workers_) w.join();
  }

  int size() const { return static_cast<int>(workers_.size()) + 1; }

  template <class Fn>
  void run(Fn& fn) {
    if (workers_.empty()) {
      fn(0);
      return;
    }
    remaining_.store(static_cast<int>(workers_.size()), std::memory_order_relaxed);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      task_ = [](void* ctx, int t) { (*static_cast<Fn*>(ctx))(t); };
      context_ = &fn;
      generation_.fetch_add(1, std::memory_order_release);
    }
    start_.notify_all();
    fn(0);
    for (int spin = 0; spin < spin_limit && remaining_.load(std::memory_order_acquire) != 0; ++spin) {
    }
    if (remaining_.load(std::memory_order_acquire) != 0) {
      std::unique_lock<std::mutex> lock(mutex_);
      done_.wait(lock, [&] { return remaining_.load(std::memory_order_acquire) == 0; });
    }
  }

 private:
  static constexpr int spin_limit = 1 << 15;  ///< relaxed loads before sleeping, about 20-50 us

  void work(int t) {
    unsigned seen = 0;
    for (;;) {
      for (int spin = 0; spin < spin_limit && generation_.load(std::memory_order_acquire) == seen; ++spin) {
      }
      void (*task)(void*, int) = nullptr;
      void* context = nullptr;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        start_.wait(lock, [&] { return generation_.load(std::memory_order_acquire) != seen; });
        if (stop_) return;
        seen = generation_.load(std::memory_order_acquire);
        task = task_;
        context = context_;
      }
      task(context, t);
      if (remaining_.fetch_sub(1, std::memory_order_acq_rel) == 1) {
        std::lock_guard<std::mutex> lock(mutex_);
        done_.notify_one();
      }
    }
  }

  std::mutex mutex_;
  std::condition_variable start_;
  std::condition_variable done_;
  std::atomic<unsigned> generation_{0};
  std::atomic<int> remaining_{0};
  bool stop_ = false;
  void (*task_)(void*, int) = nullptr;
  void* context_ = nullptr;
  std::vector<std::thread> workers_;
};

}  // namespace springs::detail
