#pragma once
// Counting a node's image allocations (linked into tests only; installed with the testing library): an OpenCV
// allocator that counts the matrices of at least `bytes` bytes it allocates, and a scope that installs it.
//
//   gf::testing::ImageCounter images(frame.total() / 4);  // "image-sized": a quarter of a frame's pixels, as the bench
//   { gf::testing::InstalledAllocator hook(&images); runner.run(); }
//   EXPECT_EQ(images.count.load(), 0);
#include <atomic>
#include <cstddef>

#include <opencv2/core.hpp>

namespace gf::testing {

/// Counts the matrix allocations of at least `bytes` bytes (data the Mat owns, not wrapped user data).
class ImageCounter : public cv::MatAllocator {
 public:
  explicit ImageCounter(std::size_t bytes) : base_(cv::Mat::getStdAllocator()), bytes_(bytes) {}
  cv::UMatData* allocate(int dims, const int* sizes, int type, void* data, size_t* step, cv::AccessFlag flags,
                         cv::UMatUsageFlags usage) const override {
    cv::UMatData* u = base_->allocate(dims, sizes, type, data, step, flags, usage);
    if (!data && u && u->size >= bytes_) count.fetch_add(1);
    return u;
  }
  bool allocate(cv::UMatData* u, cv::AccessFlag flags, cv::UMatUsageFlags usage) const override {
    return base_->allocate(u, flags, usage);
  }
  void deallocate(cv::UMatData* u) const override { base_->deallocate(u); }
  mutable std::atomic<int> count{0};

 private:
  cv::MatAllocator* base_;
  std::size_t bytes_;
};

/// The allocator for a scope; the one before it comes back after (OpenCV 4.6 has no null default). Matrices
/// allocated inside are freed through the allocator that made them, so they may outlive the scope.
struct InstalledAllocator {
  explicit InstalledAllocator(cv::MatAllocator* a) : before(cv::Mat::getDefaultAllocator()) { cv::Mat::setDefaultAllocator(a); }
  ~InstalledAllocator() { cv::Mat::setDefaultAllocator(before); }
  InstalledAllocator(const InstalledAllocator&) = delete;
  InstalledAllocator& operator=(const InstalledAllocator&) = delete;
  cv::MatAllocator* before;
};

}  // namespace gf::testing
