#include "core/thread_pool.h"

#include <algorithm>
#include <string>
#include <system_error>
#include <utility>

#include "core/error.h"

namespace finforge {

int resolve_thread_count(int requested) {
  if (requested > kMaxThreads)
    throw InputError("threads: " + std::to_string(requested) + " is out of range (expected 0 .. " +
                     std::to_string(kMaxThreads) + "; 0 is every core)");
  return requested > 0 ? requested : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
}

ThreadPool::ThreadPool(int threads) {
  if (threads <= 1) return;
  workers_.reserve(threads);
  // When the system refuses a thread, the pool works with those it has: results never depend on their
  // number, and a half-built pool must not be left for std::terminate.
  for (int i = 0; i < threads; ++i) {
    try {
      workers_.emplace_back([this] { worker_loop(); });
    } catch (const std::system_error&) {
      break;
    }
  }
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  work_ready_.notify_all();
  for (auto& w : workers_) w.join();
}

void ThreadPool::parallel_for(std::size_t count, const std::function<void(std::size_t)>& fn) {
  if (workers_.empty()) {
    for (std::size_t i = 0; i < count; ++i) fn(i);
    return;
  }
  if (count == 0) return;
  std::unique_lock lock(mutex_);
  job_ = &fn;
  job_count_ = count;
  next_index_ = 0;
  finished_ = 0;
  error_ = nullptr;
  ++generation_;
  work_ready_.notify_all();
  work_done_.wait(lock, [this] { return finished_ == job_count_; });
  job_ = nullptr;
  if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
}

// Called with the lock released; takes it to record a failure.
void ThreadPool::run_one(const std::function<void(std::size_t)>& fn, std::size_t i) {
  try {
    fn(i);
  } catch (...) {
    std::lock_guard lock(mutex_);
    if (!error_ || i < error_index_) {
      error_ = std::current_exception();
      error_index_ = i;
    }
  }
}

void ThreadPool::worker_loop() {
  long seen_generation = 0;
  std::unique_lock lock(mutex_);
  for (;;) {
    work_ready_.wait(lock, [&] { return stopping_ || (job_ != nullptr && generation_ != seen_generation); });
    if (stopping_) return;
    seen_generation = generation_;
    while (next_index_ < job_count_) {
      const std::size_t i = next_index_++;
      const auto* fn = job_;
      lock.unlock();
      run_one(*fn, i);
      lock.lock();
      if (++finished_ == job_count_) work_done_.notify_all();
    }
  }
}

}  // namespace finforge
