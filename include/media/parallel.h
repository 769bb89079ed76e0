// SPDX-License-Identifier: Apache-2.0
// Long computations: cooperative cancellation, and the thread pool of the table builders.
//
// Cancellation.  The caller owns a media::Cancel and may request() it from any thread (a signal
// watcher, a UI, a deadline); the computation polls it between small steps (a texel, a solver
// iteration, a ray: Cancel::check(), a relaxed atomic load) and, once it is requested, unwinds by
// throwing media::Cancelled.  A Cancel may have a parent: it then also reads as requested when the
// parent is (parallel_for's stop token is the caller's token plus its own failure flag).
//
// parallel_for.  A fixed set of items handed out in order to a few workers, the calling thread one
// of them.  Whatever an item or the progress callback throws stops the pool: the other workers
// take no further item and stop at their next stop.check(), every worker is joined, and the first
// exception is rethrown on the calling thread (an exception escaping a std::thread, or a joinable
// std::thread destroyed by unwinding, would call std::terminate).
#ifndef MEDIA_PARALLEL_H
#define MEDIA_PARALLEL_H

#include <algorithm>
#include <atomic>
#include <exception>
#include <functional>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

namespace media {

// Thrown by a computation whose Cancel was requested.
class Cancelled : public std::runtime_error {
 public:
  Cancelled() : std::runtime_error("cancelled") {}
};

class Cancel {
 public:
  Cancel() = default;
  explicit Cancel(const Cancel* parent) : parent_(parent) {}
  Cancel(const Cancel&) = delete;
  Cancel& operator=(const Cancel&) = delete;

  void request() noexcept { flag_.store(true, std::memory_order_relaxed); }
  bool requested() const noexcept {
    return flag_.load(std::memory_order_relaxed) || (parent_ != nullptr && parent_->requested());
  }
  void check() const {
    if (requested()) throw Cancelled();
  }

 private:
  std::atomic<bool> flag_{false};
  const Cancel* parent_ = nullptr;
};

// Workers for `items` items: `threads` (0: one per hardware thread), at most one per item, ≥ 1.
inline int worker_count(int threads, int items) {
  const int n = threads > 0 ? threads : int(std::max(1u, std::thread::hardware_concurrency()));
  return std::max(1, std::min(n, items));
}

// Runs work(item, stop) for every item in [0, items) on worker_count(threads, items) workers, the
// calling thread among them.  progress(fraction of the items done), if set, is called on the
// calling thread after each item it completes.  `stop` reads as requested once `cancel` (if given)
// is, or once an item or a progress call threw: work should call stop.check() between its small
// steps.  Returns when every item completed; otherwise throws, after joining every worker, the
// first exception an item or progress threw, or Cancelled.
template <class F>
void parallel_for(int items, int threads, F&& work, const Cancel* cancel = nullptr,
                  const std::function<void(double)>& progress = {}) {
  Cancel stop(cancel);
  std::atomic<int> next{0}, done{0};
  std::mutex mutex;
  std::exception_ptr first;
  auto run = [&](bool caller, int i) {
    try {
      for (; i < items && !stop.requested(); i = next++) {
        work(i, static_cast<const Cancel&>(stop));
        const int d = ++done;
        if (caller && progress) progress(double(d) / double(items));
      }
    } catch (...) {
      const std::lock_guard<std::mutex> lock(mutex);
      if (!first) first = std::current_exception();
      stop.request();
    }
  };
  const int n = worker_count(threads, items);
  // The calling thread claims its first item before the workers start: it reports the progress,
  // and workers that outran it (short items) would otherwise leave it none to report after.
  const int first_item = next++;
  std::vector<std::thread> pool;
  pool.reserve(std::size_t(n - 1));
  try {
    for (int i = 1; i < n; ++i) pool.emplace_back([&] { run(false, next++); });
  } catch (...) {  // no thread for a worker: stop and join those started
    stop.request();
    for (std::thread& t : pool) t.join();
    throw;
  }
  run(true, first_item);
  for (std::thread& t : pool) t.join();
  if (first) std::rethrow_exception(first);
  if (done.load() < items) throw Cancelled();
}

}  // namespace media

#endif  // MEDIA_PARALLEL_H
