#pragma once
// The one data-parallel loop of the core, on TBB's shared worker pool (no module keeps threads of
// its own). An exception thrown by `body` on any worker cancels the remaining iterations and is
// rethrown on the calling thread.
#include <cstddef>
#include <functional>

namespace gts {

// Calls body(i) for every i in [begin, end), on up to `threads` threads (0 = all hardware
// threads), in no particular order. Each index is its own task: use it for work items that take
// a millisecond or more (a view, an object), not for pixels.
void parallelFor(std::size_t begin, std::size_t end, const std::function<void(std::size_t)>& body,
                 int threads = 0);

// While one lives, every parallelFor called on this thread runs its loop on this thread alone.
// Work meant to use only spare time (a thread at idle priority) stays on that thread instead of
// handing half of its loops to workers that run at normal priority.
class SerialOnThisThread {
 public:
  SerialOnThisThread();
  ~SerialOnThisThread();
  SerialOnThisThread(const SerialOnThisThread&) = delete;
  SerialOnThisThread& operator=(const SerialOnThisThread&) = delete;

 private:
  bool previous_;
};

}  // namespace gts
