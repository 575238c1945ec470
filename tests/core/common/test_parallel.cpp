// The one parallel loop: every index once, errors rethrown on the caller, and a serial scope
// that keeps a thread's loops on that thread.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <mutex>
#include <set>
#include <stdexcept>
#include <thread>
#include <vector>

#include "gts/common/parallel.h"

namespace {

// The threads that ran the items of a loop over `n` items that each take a moment (so that a
// second thread, where there is one, gets some of them).
std::set<std::thread::id> threadsOfALoop(std::size_t n) {
  std::mutex mutex;
  std::set<std::thread::id> ids;
  gts::parallelFor(0, n, [&](std::size_t) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    std::lock_guard<std::mutex> lock(mutex);
    ids.insert(std::this_thread::get_id());
  });
  return ids;
}

}  // namespace

TEST(ParallelFor, CallsEveryIndexOnce) {
  std::vector<std::atomic<int>> calls(200);
  gts::parallelFor(0, calls.size(), [&](std::size_t i) { ++calls[i]; });
  for (const auto& c : calls)
    EXPECT_EQ(c.load(), 1);
}

TEST(ParallelFor, RethrowsAWorkersErrorOnTheCaller) {
  EXPECT_THROW(gts::parallelFor(0, 50,
                                [](std::size_t i) {
                                  if (i == 17) throw std::runtime_error("item 17");
                                }),
               std::runtime_error);
}

TEST(ParallelFor, ASerialScopeKeepsTheLoopOnItsThread) {
  if (std::thread::hardware_concurrency() < 2) GTEST_SKIP() << "one hardware thread";
  // Without the scope the loop uses more than this thread (a survey's loops would run partly at
  // normal priority on the workers).
  EXPECT_GT(threadsOfALoop(64).size(), 1u);
  {
    const gts::SerialOnThisThread serial;
    const auto ids = threadsOfALoop(64);
    ASSERT_EQ(ids.size(), 1u);
    EXPECT_EQ(*ids.begin(), std::this_thread::get_id());
    { const gts::SerialOnThisThread nested; }
    // The inner scope's end did not end the outer one.
    EXPECT_EQ(threadsOfALoop(16).size(), 1u);
  }
  // The scope holds for its own thread only: a loop another thread starts while it lives is
  // parallel, and so is this thread's once it has ended.
  std::size_t other = 0;
  {
    const gts::SerialOnThisThread serial;
    std::thread t([&] { other = threadsOfALoop(64).size(); });
    t.join();
  }
  EXPECT_GT(other, 1u);
  EXPECT_GT(threadsOfALoop(64).size(), 1u);
}
