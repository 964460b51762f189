// SPDX-License-Identifier: MIT
#pragma once
// Python code called from C++ that runs without the GIL: a progress callback and Ctrl-C.
// A callback takes the GIL, runs Python, and on an exception (also KeyboardInterrupt from
// Python's signal handler, checked with PyErr_CheckSignals on the main thread) records it and
// asks the C++ run to stop; the binding re-raises it once the run has returned and the GIL is
// held again. The run itself never sees a Python exception.
#include <atomic>
#include <chrono>
#include <exception>
#include <functional>
#include <mutex>
#include <optional>
#include <thread>

#include <pybind11/pybind11.h>

namespace vibroimpact::python {

namespace py = pybind11;

class PythonCallbacks {
 public:
  /// `callback`: None or a callable; it cancels the run by returning False or by raising.
  explicit PythonCallbacks(py::object callback) : callback_(std::move(callback)) {}

  /// Calls the callback with `args` (GIL taken here); false: stop the run.
  template <class... Args>
  bool call(Args&&... args) {
    py::gil_scoped_acquire gil;
    if (stopped()) return false;
    try {
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      if (callback_.is_none()) return true;
      const py::object answer = callback_(std::forward<Args>(args)...);
      if (!answer.is_none() && !answer.cast<bool>()) {
        std::lock_guard<std::mutex> lock(mutex_);
        cancelled_ = true;
        return false;
      }
      return true;
    } catch (py::error_already_set& e) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!error_) error_.emplace(std::move(e));
      return false;
    }
  }

  /// Only Ctrl-C (with the GIL, from the thread that called the binding).
  bool check_signals() {
    py::gil_scoped_acquire gil;
    if (PyErr_CheckSignals() == 0) return !stopped();
    std::lock_guard<std::mutex> lock(mutex_);
    if (!error_) error_.emplace();
    return false;
  }

  bool stopped() {
    std::lock_guard<std::mutex> lock(mutex_);
    return cancelled_ || error_.has_value();
  }
  bool cancelled() const { return cancelled_; }  // by the callback's False (after the run)

  /// With the GIL, after the run: raises the recorded exception, if any.
  void rethrow() {
    if (!error_) return;
    py::error_already_set e = std::move(*error_);
    error_.reset();
    throw e;
  }
  bool has_error() const { return error_.has_value(); }
  /// The recorded exception as a Python object (to attach partial results), or None.
  py::object error_value() const { return error_ ? error_->value() : py::none(); }

 private:
  py::object callback_;
  std::mutex mutex_;
  bool cancelled_ = false;
  std::optional<py::error_already_set> error_;
};

/// Runs `work` without the GIL on a worker thread while the calling thread checks for Ctrl-C
/// every 20 ms; Ctrl-C (or a callback's stop) sets `cancel`, which the run reads. The run's own
/// exception is rethrown here; a recorded Python one is for the caller (callbacks.rethrow()).
template <class Work>
void run_interruptible(Work&& work, std::atomic<bool>& cancel, PythonCallbacks& callbacks) {
  std::atomic<bool> done{false};
  std::exception_ptr failure;
  {
    py::gil_scoped_release release;
    std::thread worker([&] {
      try {
        work();
      } catch (...) {
        failure = std::current_exception();
      }
      done.store(true);
    });
    while (!done.load()) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      if (!callbacks.check_signals()) cancel.store(true);
    }
    worker.join();
  }
  if (failure) std::rethrow_exception(failure);
}

/// With the GIL, after an interruptible run: raises the recorded exception (KeyboardInterrupt
/// after Ctrl-C) with `partial` attached as its `partial_result`; else returns `partial`.
inline py::object result_or_rethrow(PythonCallbacks& callbacks, py::object partial) {
  if (callbacks.has_error()) {
    py::object error = callbacks.error_value();
    if (!error.is_none()) py::setattr(error, "partial_result", partial);
    callbacks.rethrow();
  }
  return partial;
}

}  // namespace vibroimpact::python
