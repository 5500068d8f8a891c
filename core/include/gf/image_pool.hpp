#pragma once
/// @file image_pool.hpp
/// A node's output images, reused once every packet that carried them is gone.
///
/// A node that emits an image every frame takes it from its own pool instead of allocating it:
///
///     Mask m;
///     m.mask = pool_.get(frame.size(), CV_8UC1);   // content undefined: write every pixel (or setTo first)
///     cv::threshold(sim, m.mask, 0, 255, cv::THRESH_OTSU);  // writes into it: same size and type, no allocation
///     ctx.emit(kMask, std::move(m));
///
/// A buffer is handed out again only when the pool holds its last reference (OpenCV's reference count is 1): every
/// packet, queue, observer and sink copy that shared it has let go. A consumer that keeps an image keeps its buffer
/// out of the pool, so nothing it holds is overwritten. A node runs on one thread at a time, so a pool needs no lock;
/// the count is read with an acquire load, pairing with OpenCV's atomic release on the thread that let go.
#include <cstddef>
#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "gf/types.hpp"  // GF_API

namespace gf {

class GF_API ImagePool {
 public:
  /// At most `capacity` buffers are kept: as many as frames can hold one at once downstream (the queues' depth and
  /// the frames in flight). Past that, get() allocates without keeping.
  explicit ImagePool(std::size_t capacity = 16) : capacity_(capacity) {}

  /// An image of `size` and `type`: a kept buffer no one else holds, or a new one. Its pixels are undefined.
  cv::Mat get(cv::Size size, int type);

  /// Buffers allocated so far (kept or not) and get() calls served by a kept buffer.
  std::uint64_t allocated() const { return allocated_; }
  std::uint64_t reused() const { return reused_; }
  std::size_t kept() const { return bufs_.size(); }

  /// False in a ThreadSanitizer build of the core: there every get() allocates (TSan cannot see OpenCV's reference
  /// counting, so a reused buffer would be reported as a race).
  static bool reuses();

 private:
  std::size_t capacity_;
  std::vector<cv::Mat> bufs_;
  std::uint64_t allocated_ = 0, reused_ = 0;
};

}  // namespace gf
