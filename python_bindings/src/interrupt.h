// SPDX-License-Identifier: Apache-2.0
// Long calls that answer Ctrl-C: the work runs on a worker thread with the GIL released while the
// calling (Python) thread waits for it, checking every 20 ms for signals (PyErr_CheckSignals, which
// runs Python's handlers: the default SIGINT handler raises KeyboardInterrupt).  When a handler
// raises, the work's media::Cancel is requested; the work polls it (a texel, a solver iteration, a
// ray) and unwinds; the thread is joined and the handler's exception is raised.  Anything else the
// work throws (a ValidationError, a Python callback's exception) is rethrown as it came.
//
// Python callbacks called by the work (a progress function) take the GIL themselves
// (py::gil_scoped_acquire); they run on the worker thread.  Signals are only delivered to the main
// thread, so a call made from another Python thread cannot be interrupted (as in CPython itself).
#ifndef POLYVOL_PYTHON_INTERRUPT_H
#define POLYVOL_PYTHON_INTERRUPT_H

#include <chrono>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <optional>
#include <thread>
#include <type_traits>
#include <utility>

#include "common.h"
#include "media/parallel.h"

namespace pv {

// Runs work(cancel) → R (not void) as above; call with the GIL held.
template <class F>
auto interruptible(F&& work) -> std::invoke_result_t<F&, const media::Cancel&> {
  using R = std::invoke_result_t<F&, const media::Cancel&>;
  media::Cancel cancel;
  std::optional<R> result;
  std::exception_ptr error;
  std::mutex mutex;
  std::condition_variable cv;
  bool finished = false;
  std::optional<py::error_already_set> raised;  // the signal handler's exception
  {
    py::gil_scoped_release nogil;
    std::thread worker([&] {
      try {
        result.emplace(work(static_cast<const media::Cancel&>(cancel)));
      } catch (...) {
        error = std::current_exception();
      }
      const std::lock_guard<std::mutex> lock(mutex);
      finished = true;
      cv.notify_one();
    });
    std::unique_lock<std::mutex> lock(mutex);
    while (!cv.wait_for(lock, std::chrono::milliseconds(20), [&] { return finished; })) {
      if (raised) continue;  // cancelled: wait for the work to unwind
      lock.unlock();
      {
        py::gil_scoped_acquire gil;
        if (PyErr_CheckSignals() != 0) raised.emplace();  // fetches (and clears) the exception
      }
      if (raised) cancel.request();
      lock.lock();
    }
    lock.unlock();
    worker.join();
  }
  if (raised) throw *raised;
  if (error) std::rethrow_exception(error);
  return std::move(*result);
}

}  // namespace pv

#endif  // POLYVOL_PYTHON_INTERRUPT_H
