#include "gts/common/parallel.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

namespace gts {

namespace {

#if defined(__has_feature)
#if __has_feature(thread_sanitizer) || __has_feature(address_sanitizer)
#define GTS_PLAIN_THREADS 1
#endif
#endif
#if defined(__SANITIZE_THREAD__) || defined(__SANITIZE_ADDRESS__)
#define GTS_PLAIN_THREADS 1
#endif

#if defined(GTS_PLAIN_THREADS)
// Under the sanitizers the same loop runs on plain threads that end with it. ThreadSanitizer
// cannot see the hand-overs inside TBB's scheduler (libtbb is not instrumented) and would
// report TBB's own bookkeeping as races; and TBB keeps its workers alive past main(), so the
// per-thread data that libraries keep for them (OpenCV's) is still held at exit, which
// LeakSanitizer reports as leaks. Our code in `body` stays checked either way.
void run(std::size_t begin, std::size_t end, const std::function<void(std::size_t)>& body,
         int threads) {
  const std::size_t n = end - begin;
  const std::size_t workers = std::min<std::size_t>(
      n, threads > 0 ? std::size_t(threads) : std::max(1u, std::thread::hardware_concurrency()));
  std::atomic<std::size_t> next{begin};
  std::atomic<bool> failed{false};
  std::exception_ptr error;
  std::mutex errorMutex;
  auto work = [&] {
    for (std::size_t i; !failed.load() && (i = next.fetch_add(1)) < end;) {
      try {
        body(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(errorMutex);
        if (!error) error = std::current_exception();
        failed.store(true);
      }
    }
  };
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < workers; ++t)
    pool.emplace_back(work);
  work();
  for (std::thread& t : pool)
    t.join();
  if (error) std::rethrow_exception(error);
}
#else
void run(std::size_t begin, std::size_t end, const std::function<void(std::size_t)>& body,
         int threads) {
  auto loop = [&] {
    // Grain 1: every index is a work item of its own (views and objects differ a lot in cost).
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(begin, end, 1),
        [&](const tbb::blocked_range<std::size_t>& r) {
          for (std::size_t i = r.begin(); i != r.end(); ++i)
            body(i);
        },
        tbb::simple_partitioner());
  };
  if (threads <= 0) {
    loop();
  } else {
    tbb::task_arena arena(threads);
    arena.execute(loop);
  }
}
#endif

thread_local bool serialHere = false;

}  // namespace

SerialOnThisThread::SerialOnThisThread() : previous_(serialHere) {
  serialHere = true;
}

SerialOnThisThread::~SerialOnThisThread() {
  serialHere = previous_;
}

void parallelFor(std::size_t begin, std::size_t end, const std::function<void(std::size_t)>& body,
                 int threads) {
  if (begin >= end) return;
  // One item or one thread: the loop itself, without a task arena or threads to set up (the
  // renderer asks for one thread per frame when views already run in parallel).
  if (end - begin == 1 || threads == 1 || serialHere) {
    for (std::size_t i = begin; i < end; ++i)
      body(i);
    return;
  }
  run(begin, end, body, threads);
}

}  // namespace gts
