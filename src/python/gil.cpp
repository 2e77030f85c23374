#include <atomic>
#include <chrono>
#include <condition_variable>
#include <mutex>
#include <optional>
#include <thread>

#include "core/error.h"
#include "python/bindings.h"

namespace py = pybind11;

namespace finforge::python {
namespace {

// Thrown through the C++ stack from with_gil(); not a std::exception, so no layer catches it as an error.
struct PythonRaised {};
// Thrown by run_interruptible()'s hook after a signal; caught there.
struct Interrupted {};

// The pending Python exception of the current without_gil() call, per thread (calls may nest in threads).
thread_local std::optional<py::error_already_set>* pending = nullptr;

}  // namespace

void without_gil(const std::function<void()>& body) {
  std::optional<py::error_already_set> raised;
  auto* const outer = pending;
  pending = &raised;
  try {
    py::gil_scoped_release release;
    body();
  } catch (const PythonRaised&) {
  } catch (...) {
    pending = outer;
    throw;
  }
  pending = outer;
  if (raised) throw std::move(*raised);
}

void with_gil(const std::function<void()>& python) {
  py::gil_scoped_acquire acquire;
  try {
    if (PyErr_CheckSignals() != 0) throw py::error_already_set();
    python();
  } catch (py::error_already_set& e) {
    if (pending == nullptr) throw;
    pending->emplace(std::move(e));
    throw PythonRaised{};
  }
}

void run_interruptible(const std::function<void(const std::function<void()>& interrupt)>& body,
                       const std::function<void()>& poll) {
  std::atomic<bool> stop = false;
  const std::function<void()> interrupt = [&stop] {
    if (stop.load(std::memory_order_relaxed)) throw Interrupted{};
  };
  std::mutex mutex;
  std::condition_variable finished;
  bool done = false;
  std::exception_ptr error;
  std::optional<py::error_already_set> raised;
  {
    py::gil_scoped_release release;
    std::thread worker([&] {
      try {
        body(interrupt);
      } catch (const Interrupted&) {
      } catch (...) {
        error = std::current_exception();
      }
      std::lock_guard lock(mutex);
      done = true;
      finished.notify_all();
    });
    std::unique_lock lock(mutex);
    while (!finished.wait_for(lock, std::chrono::milliseconds(50), [&] { return done; })) {
      if (raised) continue;
      lock.unlock();
      {
        py::gil_scoped_acquire acquire;
        if (PyErr_CheckSignals() != 0) {
          raised.emplace();  // fetches KeyboardInterrupt (or what the handler raised)
          stop = true;
        } else if (poll) {
          try {
            poll();
          } catch (py::error_already_set& e) {
            raised.emplace(std::move(e));
            stop = true;
          }
        }
      }
      lock.lock();
    }
    lock.unlock();
    worker.join();
  }
  if (raised) throw std::move(*raised);
  if (error) std::rethrow_exception(error);
  if (poll) poll();  // the last count
}

ProgressRelay::ProgressRelay(const py::object& callback) : callback_(callback) {
  if (!callback_.is_none() && !PyCallable_Check(callback_.ptr()))
    throw InputError("progress: not callable (expected a function taking one dict)");
  hook_ = [this](std::size_t done, std::size_t total) {
    const std::lock_guard lock(count_);
    done_ = done, total_ = total;
  };
}

std::function<void()> ProgressRelay::poll() {
  if (callback_.is_none()) return {};
  return [this] {
    std::size_t done = 0, total = 0;
    {
      const std::lock_guard lock(count_);
      done = done_, total = total_;
    }
    if (done == 0 || (done == reported_done_ && total == reported_total_)) return;
    reported_done_ = done, reported_total_ = total;
    py::dict d;
    d["done"] = done;
    d["total"] = total;
    callback_(d);
  };
}

}  // namespace finforge::python
