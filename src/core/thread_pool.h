// A fixed set of worker threads that run one indexed job at a time: parallel_for(count, fn) calls
// fn(i) for every i in [0, count) and returns when all are done; an exception thrown by fn(i) is
// rethrown on the caller (the one of the lowest i, so the error does not depend on the thread count). Threads
// live as long as the pool, so per-thread state (ODE's thread data) is set up once per worker, not once per
// batch.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace finforge {

// The one place a requested thread count of 0 ("every core") is resolved; at least 1.
// The most threads a command may ask for: far past any machine's cores, short of exhausting the system.
constexpr int kMaxThreads = 1024;
int resolve_thread_count(int requested);

class ThreadPool {
 public:
  explicit ThreadPool(int threads);  // threads <= 1: run on the calling thread
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int size() const { return static_cast<int>(workers_.size()) + (workers_.empty() ? 1 : 0); }
  void parallel_for(std::size_t count, const std::function<void(std::size_t)>& fn);

 private:
  void worker_loop();
  void run_one(const std::function<void(std::size_t)>& fn, std::size_t i);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable work_ready_, work_done_;
  const std::function<void(std::size_t)>* job_ = nullptr;
  std::size_t job_count_ = 0, next_index_ = 0, finished_ = 0;
  long generation_ = 0;
  std::exception_ptr error_;  // the first failure of the current job, by index
  std::size_t error_index_ = 0;
  bool stopping_ = false;
};

}  // namespace finforge
