#include "gts/common/parallel.h"

#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

namespace gts {

void parallelFor(std::size_t begin, std::size_t end, const std::function<void(std::size_t)>& body,
                 int threads) {
  if (begin >= end) return;
  auto run = [&] {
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
    run();
  } else {
    tbb::task_arena arena(threads);
    arena.execute(run);
  }
}

}  // namespace gts
