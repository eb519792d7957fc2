// Long calls from Python: the work runs on a worker thread without the GIL
// (other Python threads run meanwhile), while the calling thread wakes every
// 50 ms to deliver progress to an optional callback and to check for Ctrl-C.
// On KeyboardInterrupt the work is asked to stop (`cancel`: the DEM's
// interrupt flag, an optimizer's stop request), the worker is joined and the
// KeyboardInterrupt propagates; the library's own rule — files are written
// whole or not at all — leaves no partial output.
#pragma once

#include <atomic>
#include <chrono>
#include <exception>
#include <functional>
#include <optional>
#include <thread>

#include <pybind11/pybind11.h>

namespace grft::py {

/// Progress published by the work, read by the calling thread.
struct Progress {
  std::atomic<double> done{0};
  std::atomic<double> total{0};
};

template <class R>
R RunInterruptible(const std::function<R(Progress&)>& work, const pybind11::object& progress_callback,
                   const std::function<void()>& cancel) {
  Progress progress;
  std::optional<R> result;
  std::exception_ptr error;
  std::atomic<bool> finished{false};
  std::thread worker([&] {
    try {
      result.emplace(work(progress));
    } catch (...) {
      error = std::current_exception();
    }
    finished = true;
  });
  double last_done = -1;
  try {
    while (!finished) {
      {
        pybind11::gil_scoped_release release;
        for (int i = 0; i < 50 && !finished; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
      if (PyErr_CheckSignals() != 0) throw pybind11::error_already_set();
      const double d = progress.done;
      if (!progress_callback.is_none() && d != last_done) {
        last_done = d;
        progress_callback(d, static_cast<double>(progress.total));
      }
    }
  } catch (...) {
    // KeyboardInterrupt (or an exception from the callback): stop the work
    // and wait for it before the exception leaves this frame.
    if (cancel) cancel();
    {
      pybind11::gil_scoped_release release;
      worker.join();
    }
    throw;
  }
  worker.join();
  // The work may finish between two polls: the callback still sees the
  // final count once.
  if (!progress_callback.is_none() && static_cast<double>(progress.done) != last_done && !error)
    progress_callback(static_cast<double>(progress.done), static_cast<double>(progress.total));
  if (error) std::rethrow_exception(error);
  return std::move(*result);
}

}  // namespace grft::py
