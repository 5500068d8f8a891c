#include "gf/image_pool.hpp"

// ThreadSanitizer cannot see OpenCV's reference counting: libopencv_core is not instrumented, and since OpenCV 4 a
// Mat's copy, assignment and release are compiled there. A buffer let go on one thread and reused on another would
// look like a race between its last reader and its next writer (TSan sees our acquire load, not the release it pairs
// with). Built with TSan, the pool hands out a new buffer every time, so TSan checks everything else; the reuse is
// checked by the ImagePool tests and runs under ASan.
#if defined(__SANITIZE_THREAD__)
#define GF_POOL_REUSES 0
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer)
#define GF_POOL_REUSES 0
#endif
#endif
#ifndef GF_POOL_REUSES
#define GF_POOL_REUSES 1
#endif

namespace gf {

bool ImagePool::reuses() { return GF_POOL_REUSES != 0; }

namespace {
// Only the pool holds `m`: OpenCV's count of the references to its data is 1 (acquire: pairs with the release of the
// thread that dropped the last other reference, so its reads of the pixels happened before our writes).
bool only_ours(const cv::Mat& m) { return m.u && __atomic_load_n(&m.u->refcount, __ATOMIC_ACQUIRE) == 1; }
}  // namespace

cv::Mat ImagePool::get(cv::Size size, int type) {
  if (!GF_POOL_REUSES) {
    ++allocated_;
    return cv::Mat(size, type);
  }
  cv::Mat* free_other = nullptr;  // a kept buffer no one holds, of another size or type
  for (cv::Mat& b : bufs_) {
    if (!only_ours(b)) continue;
    if (b.size() == size && b.type() == type) {
      ++reused_;
      return b;
    }
    if (!free_other) free_other = &b;
  }
  ++allocated_;
  if (bufs_.size() < capacity_) {
    bufs_.emplace_back(size, type);
    return bufs_.back();
  }
  // Full: a free buffer of another size (the stream changed size) makes room; otherwise this one is not kept.
  if (free_other) {
    *free_other = cv::Mat(size, type);
    return *free_other;
  }
  return cv::Mat(size, type);
}

}  // namespace gf
