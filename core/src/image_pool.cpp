#include "gf/image_pool.hpp"

namespace gf {

namespace {
// Only the pool holds `m`: OpenCV's count of the references to its data is 1 (acquire: pairs with the release of the
// thread that dropped the last other reference, so its reads of the pixels happened before our writes).
bool only_ours(const cv::Mat& m) { return m.u && __atomic_load_n(&m.u->refcount, __ATOMIC_ACQUIRE) == 1; }
}  // namespace

cv::Mat ImagePool::get(cv::Size size, int type) {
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
