// Recycling allocator for the output images. Profiling a 640 x 480 frame showed close to half
// its time in first-touch page faults of freshly allocated images (glibc hands buffers of this
// size back to the kernel on free, so every frame faulted them in again). Buffers freed by the
// caller come back here and are reused by the next render of the same size instead.
#include <cstdlib>
#include <mutex>
#include <opencv2/core.hpp>
#include <vector>

#include "render_impl.h"

namespace gts::render_detail {

namespace {

class RecyclingAllocator final : public cv::MatAllocator {
 public:
  cv::UMatData* allocate(int dims, const int* sizes, int type, void* data0, size_t* step,
                         cv::AccessFlag, cv::UMatUsageFlags) const override {
    // Dense layout, as OpenCV's own allocator computes it (honouring a caller's steps for
    // user-provided data).
    size_t total = CV_ELEM_SIZE(type);
    for (int i = dims - 1; i >= 0; --i) {
      if (step) {
        if (data0 && step[i] != cv::Mat::AUTO_STEP)
          total = step[i];
        else
          step[i] = total;
      }
      total *= size_t(sizes[i]);
    }
    auto* u = new cv::UMatData(this);
    u->size = total;
    if (data0) {
      u->data = u->origdata = static_cast<uchar*>(data0);
      u->flags |= cv::UMatData::USER_ALLOCATED;
    } else {
      u->data = u->origdata = take(total);
    }
    return u;
  }

  bool allocate(cv::UMatData* u, cv::AccessFlag, cv::UMatUsageFlags) const override {
    return u != nullptr;
  }

  void deallocate(cv::UMatData* u) const override {
    if (!u) return;
    if (!(u->flags & cv::UMatData::USER_ALLOCATED)) give(u->origdata, u->size);
    u->origdata = nullptr;
    delete u;
  }

 private:
  struct Buffer {
    uchar* data;
    size_t size;
  };
  // A few frames' worth of every output kind; more would only hold memory nobody reuses.
  static constexpr size_t kMaxBuffers = 16;
  static constexpr size_t kMaxBytes = size_t(96) << 20;

  uchar* take(size_t size) const {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (size_t i = 0; i < free_.size(); ++i) {
        if (free_[i].size != size) continue;
        uchar* data = free_[i].data;
        free_bytes_ -= size;
        free_[i] = free_.back();
        free_.pop_back();
        return data;
      }
    }
    return static_cast<uchar*>(cv::fastMalloc(size));
  }

  void give(uchar* data, size_t size) const {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (free_.size() < kMaxBuffers && free_bytes_ + size <= kMaxBytes) {
        free_.push_back({data, size});
        free_bytes_ += size;
        return;
      }
    }
    cv::fastFree(data);
  }

  mutable std::mutex mutex_;
  mutable std::vector<Buffer> free_;
  mutable size_t free_bytes_ = 0;
};

}  // namespace

cv::MatAllocator* outputAllocator() {
  // Never destroyed: images handed to callers may outlive every Renderer and even main().
  static auto* allocator = new RecyclingAllocator;
  return allocator;
}

}  // namespace gts::render_detail
